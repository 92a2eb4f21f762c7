#include "granular/fire.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "granular/error.hpp"

namespace granular {

FireRelaxation::FireRelaxation(const FireParameters& p, double dt) : p_(p) {
  std::vector<std::string> problems = p_.validate();
  if (!(std::isfinite(dt) && dt > 0.0)) {
    problems.push_back(fmt::format("FIRE needs a positive finite time step, got dt = {:.6g} (check time.dt)", dt));
  }
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);
  restart(dt);
}

void FireRelaxation::restart(double dt, double dt_max_cap) {
  dt_ = dt;
  dt_max_ = std::min(p_.dt_max_factor * dt, dt_max_cap);
  dt_min_ = p_.dt_min_factor * dt;
  alpha_ = p_.alpha_start;
  positive_steps_ = 0;
  resets_ = 0;
  steps_ = 0;
  since_reset_ = 0.0;
}

void FireRelaxation::step(World& w) {
  // Suspended for this step only: whoever steps the world next (the MD phase, a
  // test, the GUI's single step) gets the full law.
  w.set_dashpot_suspended(true);
  w.step(dt_);
  w.set_dashpot_suspended(false);
  since_reset_ += dt_;
  ++steps_;
}

void FireRelaxation::update(World& w) {
  const State& s = w.state();
  // F1: the power of the force (the springs' alone: the dashpot is suspended).
  // |u|^2 = sum m v^2, |g|^2 = sum F^2 / m (mass-weighted coordinates). Each sum
  // over the world's grain ranges (both cores on a large packing).
  const auto sums = w.sums_over_grains<2>([&](int begin, int c_end) {
    const int c = c_end - begin;
    const auto fx = s.fx.segment(begin, c), fy = s.fy.segment(begin, c);
    const auto vx = s.vx.segment(begin, c), vy = s.vy.segment(begin, c);
    return std::array<double, 2>{(fx * vx + fy * vy).sum(),
                                 (s.inv_mass.segment(begin, c) * (fx.square() + fy.square())).sum()};
  });
  const double power = sums[0];
  const double g = std::sqrt(sums[1]);
  if (g == 0.0) return;  // no force anywhere (no contacts): nothing to relax, keep the MD
  if (power > 0.0) {
    // F2
    // |u|^2 = 2 E_k, which the step has just summed (doubling a halved sum is exact).
    const double u = std::sqrt(2.0 * w.kinetic_energy());
    w.blend_velocities(1.0 - alpha_, alpha_ * u / g);
    // F3
    if (++positive_steps_ > p_.n_min) {
      dt_ = std::min(dt_ * p_.f_inc, dt_max_);
      alpha_ *= p_.f_alpha;
    }
  } else {
    // F4: uphill; stop, cut the step (not below dt_min, and not in the first n_min
    // steps of a minimisation: FIRE 2.0's initial delay), mix strongly again.
    w.blend_velocities(0.0, 0.0);
    if (steps_ > p_.n_min) {
      dt_ = std::max(dt_ * p_.f_dec, dt_min_);
      alpha_ = p_.alpha_start;
    }
    positive_steps_ = 0;
    ++resets_;
    since_reset_ = 0.0;
  }
}

double FireRelaxation::max_force(const World& w) {
  const State& s = w.state();
  if (s.n_free == 0) return 0.0;
  return std::sqrt(max_force2(w));
}

double max_force2(const World& w) {
  const State& s = w.state();
  if (s.n_free == 0) return 0.0;
  return w.max_over_grains([&](int begin, int end) {
    const int c = end - begin;
    return (s.fx.segment(begin, c).square() + s.fy.segment(begin, c).square()).maxCoeff();
  });
}

void FireRelaxation::restore(const Progress& p) {
  dt_ = p.dt;
  dt_max_ = p.dt_max;
  dt_min_ = p.dt_min;
  alpha_ = p.alpha;
  positive_steps_ = p.positive_steps;
  resets_ = p.resets;
  steps_ = p.steps;
  since_reset_ = p.since_reset;
}

UniformInertia with_uniform_inertia(const World& w) {
  State s = w.state();
  const int n = s.n_free;
  double lo = 0.0, hi = 0.0;
  reduced_mass_range(s, lo, hi);
  // Masses already equal stay as they are (the mean of equal values can round
  // off by an ulp): applied twice, the same world.
  if (n > 0 && s.mass.head(n).minCoeff() != s.mass.head(n).maxCoeff()) {
    const double mean = s.mass.head(n).mean();
    s.mass.head(n) = mean;
    s.inv_mass.head(n) = 1.0 / mean;
  }
  s.vx.setZero();
  s.vy.setZero();
  double lo_u = 0.0, hi_u = 0.0;
  reduced_mass_range(s, lo_u, hi_u);
  WorldSettings ws = w.settings();
  if (n > 0) ws.dt *= std::sqrt(lo_u / lo);  // collision times go as sqrt(m_ij)
  StabilityInfo st = stability_info(lo_u, hi_u, ws.law.k_n, ws.law.gamma_n, ws.dt, ws.damping);
  return {World(std::move(s), w.box(), ws), st};
}

World with_model_inertia(const World& minimised, const World& model) {
  State s = minimised.state();
  s.mass = model.state().mass;
  s.inv_mass = model.state().inv_mass;
  s.vx.setZero();
  s.vy.setZero();
  return World(std::move(s), minimised.box(), model.settings());
}

}  // namespace granular
