#include "granular/world.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "granular/error.hpp"

namespace granular {
namespace {

class PhaseTimer {
 public:
  explicit PhaseTimer(double& slot) : slot_(slot), t0_(std::chrono::steady_clock::now()) {}
  ~PhaseTimer() {
    slot_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double& slot_;
  std::chrono::steady_clock::time_point t0_;
};

double wrap(double v, double period) {
  if (v >= period) v -= period;
  if (v < 0.0) v += period;
  if (v >= period || v < 0.0) v -= period * std::floor(v / period);  // far outside: rare
  return v;
}

}  // namespace

World::World(State s, Box box, WorldSettings settings)
    : s_(std::move(s)), box_(box), settings_(settings) {
  if (settings_.threads > 1) workspace_ = std::make_shared<ForceWorkspace>(settings_.threads);
  list_.build(s_, box_, settings_.skin);
  totals_ = compute_contact_forces(s_, box_, list_, settings_.law, s_.vx, s_.vy, true);
  last_dissipation_ = totals_.dissipation;
  kinetic_ = 0.5 * (s_.mass.head(s_.n_free) *
                    (s_.vx.head(s_.n_free).square() + s_.vy.head(s_.n_free).square()))
                       .sum();
  wall_load_ = granular::wall_load(s_);
  ledger_.kinetic = kinetic_;
  ledger_.potential = totals_.potential;
  ledger_.initial = ledger_.total();
}

World::World(State s, Box box, WorldSettings settings, const Counters& restore)
    : s_(std::move(s)), box_(box), settings_(settings) {
  if (settings_.threads > 1) workspace_ = std::make_shared<ForceWorkspace>(settings_.threads);
  list_.build(s_, box_, settings_.skin);
  const int n = s_.n_free;
  kinetic_ = 0.5 * (s_.mass.head(n) * (s_.vx.head(n).square() + s_.vy.head(n).square())).sum();
  wall_load_ = granular::wall_load(s_);
  time_ = restore.time;
  steps_ = restore.steps;
  ledger_ = restore.ledger;
  last_dissipation_ = restore.last_dissipation;
  totals_.potential = ledger_.potential;  // what the next wall move books its work against
  totals_.dissipation = last_dissipation_;
}

void World::step() {
  integrate_first_half();
  update_neighbours();
  compute_forces();
  integrate_second_half();
  update_walls();
  update_observables();
  time_ += settings_.dt;
  ++steps_;
  ++profile_.steps;
}

// Seed 1.4-1.5 and the first half of 1.2-1.3: v(t + dt/2) = v(t) + a(t) dt/2,
// x(t + dt) = x(t) + v(t + dt/2) dt, which is the seed's x + v dt + a dt^2 / 2.
void World::integrate_first_half() {
  PhaseTimer timer(profile_.integrate);
  const int n = s_.n_free;
  const double h = 0.5 * settings_.dt, dt = settings_.dt;
  if (settings_.damping != DampingVelocity::HalfStep) {
    // The predicted velocity v(t) + a(t) dt needs a(t), which is still in f.
    // Walls keep velocity 0 in the tail of these arrays.
    if (damp_vx_.size() != s_.size()) damp_vx_.setZero(s_.size()), damp_vy_.setZero(s_.size());
    damp_vx_.head(n) = s_.vx.head(n) + dt * s_.fx.head(n) * s_.inv_mass.head(n);
    damp_vy_.head(n) = s_.vy.head(n) + dt * s_.fy.head(n) * s_.inv_mass.head(n);
  }
  s_.vx.head(n) += h * s_.fx.head(n) * s_.inv_mass.head(n);
  s_.vy.head(n) += h * s_.fy.head(n) * s_.inv_mass.head(n);
  s_.x.head(n) += dt * s_.vx.head(n);
  s_.y.head(n) += dt * s_.vy.head(n);
  for (int i = 0; i < n; ++i) s_.x[i] = wrap(s_.x[i], box_.width);
  if (box_.periodic_y)
    for (int i = 0; i < n; ++i) s_.y[i] = wrap(s_.y[i], box_.height);
}

void World::update_neighbours() {
  PhaseTimer timer(profile_.neighbours);
  if (list_.needs_rebuild(s_, box_)) list_.build(s_, box_, settings_.skin);
}

void World::compute_forces() {
  PhaseTimer timer(profile_.forces);
  if (settings_.damping == DampingVelocity::HalfStep) {
    totals_ = compute_contact_forces(s_, box_, list_, settings_.law, s_.vx, s_.vy, settings_.ledger, workspace_.get());
    return;
  }
  totals_ = compute_contact_forces(s_, box_, list_, settings_.law, damp_vx_, damp_vy_, settings_.ledger, workspace_.get());
}

// Second half of seed 1.2-1.3: v(t + dt) = v(t + dt/2) + a(t + dt) dt/2.
void World::integrate_second_half() {
  PhaseTimer timer(profile_.integrate);
  const int n = s_.n_free;
  const double h = 0.5 * settings_.dt;
  if (settings_.damping == DampingVelocity::Corrected) {
    half_vx_ = s_.vx.head(n);
    half_vy_ = s_.vy.head(n);
  }
  s_.vx.head(n) += h * s_.fx.head(n) * s_.inv_mass.head(n);
  s_.vy.head(n) += h * s_.fy.head(n) * s_.inv_mass.head(n);
  if (settings_.damping == DampingVelocity::Corrected && settings_.law.gamma_n != 0.0) {
    // One corrector pass: the dashpot now sees v(t + dt) from the predictor.
    totals_ = compute_contact_forces(s_, box_, list_, settings_.law, s_.vx, s_.vy, settings_.ledger, workspace_.get());
    s_.vx.head(n) = half_vx_ + h * s_.fx.head(n) * s_.inv_mass.head(n);
    s_.vy.head(n) = half_vy_ + h * s_.fy.head(n) * s_.inv_mass.head(n);
  }
}

void World::update_walls() {
  if (box_.periodic_y) return;  // no wall code in a periodic box
  PhaseTimer timer(profile_.walls);
  wall_load_ = granular::wall_load(s_);
  if (settings_.containment_interval > 0 && steps_ % settings_.containment_interval == 0) {
    for (int i = 0; i < s_.n_free; ++i) {
      if (s_.y[i] < box_.y_bottom)
        diverged("went through the bottom wall (y = " + std::to_string(s_.y[i]) + ")", i);
      if (s_.y[i] > box_.y_top)
        diverged("went through the top wall (y = " + std::to_string(s_.y[i]) + ")", i);
    }
  }
}

void World::update_observables() {
  PhaseTimer timer(profile_.observables);
  const int n = s_.n_free;
  kinetic_ = 0.5 * (s_.mass.head(n) * (s_.vx.head(n).square() + s_.vy.head(n).square())).sum();
  if (!std::isfinite(kinetic_)) {
    int bad = 0;
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(s_.vx[i]) || !std::isfinite(s_.vy[i]) || !std::isfinite(s_.x[i]) ||
          !std::isfinite(s_.y[i])) {
        bad = i;
        break;
      }
    diverged("has a non-finite position or velocity (NaN)", bad);
  }
  if (!settings_.ledger) return;
  ledger_.kinetic = kinetic_;
  ledger_.potential = totals_.potential;
  ledger_.dissipated += 0.5 * settings_.dt * (last_dissipation_ + totals_.dissipation);
  last_dissipation_ = totals_.dissipation;
  // Energy can only come from the walls' work: more than twice that (plus a
  // floor for round-off) means the integration is unstable.
  const double budget = 2.0 * (ledger_.initial + ledger_.external_work) + 1e-9 * (n + 1);
  if (ledger_.total() > budget) {
    int fastest = 0;
    double vmax = -1.0;
    for (int i = 0; i < n; ++i) {
      const double v2 = s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i];
      if (v2 > vmax) vmax = v2, fastest = i;
    }
    char what[256];
    std::snprintf(what, sizeof what,
                  "is the fastest (|v| = %.3g) while the total energy %.6g exceeds twice the work "
                  "done on the grains (%.6g): runaway energy",
                  std::sqrt(vmax), ledger_.total(), ledger_.initial + ledger_.external_work);
    diverged(what, fastest);
  }
}

void World::diverged(const std::string& what, int grain) const {
  char msg[768];
  std::snprintf(msg, sizeof msg,
                "step %lld (t = %.6g): grain %d %s. The integration is unstable: time.dt = %.6g is "
                "too large for this scene (or the compression step too big); try time.dt = %.6g "
                "(or time.dt_fraction halved), or a smaller protocol.step.",
                steps_ + 1, time_ + settings_.dt, grain, what.c_str(), settings_.dt,
                0.5 * settings_.dt);
  throw Error(ErrorKind::Divergence, msg);
}

void World::refresh_after_move() {
  const double before = totals_.potential;
  list_.build(s_, box_, settings_.skin);
  totals_ = compute_contact_forces(s_, box_, list_, settings_.law, s_.vx, s_.vy, true);
  last_dissipation_ = totals_.dissipation;
  wall_load_ = granular::wall_load(s_);
  // Positions jumped with velocities unchanged: the work done is the jump in E_p.
  ledger_.external_work += totals_.potential - before;
  ledger_.potential = totals_.potential;
}

void World::move_top_wall(double y_top) {
  granular::move_top_wall(s_, box_, y_top);
  refresh_after_move();
}

void World::scale_affine(double sx, double sy) {
  const int n = s_.n_free;
  if (box_.periodic_y) {
    box_.width *= sx;
    box_.height *= sy;
    s_.x.head(n) *= sx;
    s_.y.head(n) *= sy;
  } else {
    // x stays periodic with W; y is rescaled about the bottom row with the top row.
    s_.y.head(n) = box_.y_bottom + (s_.y.head(n) - box_.y_bottom) * sy;
    granular::move_top_wall(s_, box_, box_.y_bottom + (box_.y_top - box_.y_bottom) * sy);
  }
  refresh_after_move();
}


void reduced_mass_range(const State& s, double& m_ij_min, double& m_ij_max) {
  const int n = s.n_free;
  double lo1 = INFINITY, lo2 = INFINITY, hi1 = 0, hi2 = 0, wall_lo = INFINITY, wall_hi = 0;
  for (int i = 0; i < n; ++i) {
    const double m = s.mass[i];
    if (m < lo1) lo2 = lo1, lo1 = m; else if (m < lo2) lo2 = m;
    if (m > hi1) hi2 = hi1, hi1 = m; else if (m > hi2) hi2 = m;
  }
  for (int i = n; i < s.size(); ++i) wall_lo = std::min(wall_lo, s.mass[i]), wall_hi = std::max(wall_hi, s.mass[i]);
  auto red = [](double a, double b) { return a * b / (a + b); };
  m_ij_min = INFINITY;
  m_ij_max = 0.0;
  if (n >= 2) m_ij_min = red(lo1, lo2), m_ij_max = red(hi1, hi2);
  if (wall_hi > 0) {
    m_ij_min = std::min(m_ij_min, red(lo1, wall_lo));
    m_ij_max = std::max(m_ij_max, red(hi1, wall_hi));
  }
  if (!std::isfinite(m_ij_min)) m_ij_min = m_ij_max = lo1;  // a lone grain in a periodic box: its own mass
}

double smallest_pair_collision_time(const State& s, const ContactLaw& law) {
  if (s.n_free == 0) return std::numeric_limits<double>::infinity();
  double m_ij_min = 0, m_ij_max = 0;
  reduced_mass_range(s, m_ij_min, m_ij_max);
  return collision_time(law.k_n, law.gamma_n, m_ij_min);
}

}  // namespace granular
