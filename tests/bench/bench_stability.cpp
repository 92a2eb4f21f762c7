// Where integration breaks: a stress benchmark of the time step, the damping, the
// compression step and initial overlaps, and (--long) long-run energy behaviour.
//
//   bench_stability [--csv PATH] [--preset NAME]... [--steps S] [--quick]
//   bench_stability --long [STEPS] [--long-dt X]... [--csv PATH]
//   bench_stability [--steps S] --trace PRESET NU PARAMETER VALUE
//
// Envelope. Each preset's own sweep is run and the World is copied (ledger and
// all) at relaxed states below, near and above nu_c. From each copy one parameter
// is pushed up, the others left at the preset's values, and the copy is advanced
// S steps (default 4000, at least 20 slowest collision times):
//   dt        set_dt, gamma_n = 0 and the preset's gamma_n, each damping velocity
//   gamma     set_gamma at the preset's dt, each damping velocity
//   jump      the top wall moved down by d (mean diameters) in one jump
//   strain    every grain and the top wall rescaled affinely by (1 - eps), not
//             relaxed: initial overlaps (at the preset dt and at the scene
//             validation's largest dt)
//   validated one trial of 5 S steps at 0.999 x the dt scene validation allows
//             (stability_bound), each damping velocity: must not fail
// The dt and validated rows are repeated with time.contact_onset = "crossing" on
// the damping velocities that claim second order with it (corrected; predicted
// too without --quick): its onset impulse must not shrink the envelope.
// and then each preset's whole sweep at that dt (sweep_at_bound rows).
// A geometric scan (ratio 1.25) finds the first unstable value; bisection then
// narrows [last stable, first unstable] to 1% (dt, gamma) or 2% (others). A trial
// fails when the engine's guard throws Error(Divergence); the failure kind (nan,
// energy, wall) is read from the message. The benchmark also checks, every step
// and independently of the guard, for the first bad step: a non-finite value, a
// free grain past a wall row's centre line, or energy appearing from nowhere
// (E_k + E_p more than 10% above its least value since the change, plus a floor):
// the guard's lag is detect - first_bad. A bad step the guard never reports is
// written as failure "undetected:<kind>".
//
// Scales. dt is reported in units of the analytic pair bound 2 sqrt(m_ij_min/k_n)
// (Verlet's limit omega0 dt < 2 for the stiffest isolated pair) and of t_col of
// the smallest pair, and next to the state's own harmonic bound 2 / omega_max,
// omega_max^2 the largest eigenvalue of M^-1/2 H M^-1/2, H the contact network's
// Hessian (Lanczos): dense packings are stiffer than one pair.
//
// Long runs (--long): 10^7 steps (or STEPS) of the seed preset's nu = 0.85 state,
// heated to a mean kinetic energy of 1e-3 a grain, at gamma = 0 (energy should
// stay bounded: max |E - E0| / E0 and the mean of the first and last tenths), at
// the preset's dt and at the largest dt validation allows for gamma = 0; then
// cyclic unrelaxed 1% affine compression and expansion at gamma = 1, 2000 steps
// each, at the same two dt (the ledger residual's change against the gross work
// done, |W| summed over the moves), once as the preset steps and once with the
// corrected damping velocity and contact_onset = "crossing" (the onset impulses
// are booked in the ledger: its residual must stay as small). --long-dt X
// (repeatable) runs them at X times 2 sqrt(m_ij_min/k_n) instead. A run the
// guard stops is reported as DIVERGED.
//
// Trace (--trace): E, E / E_min, E_k and the dissipated energy each step of one
// trial, to see how a failure starts.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"
#include "granular/scene_builder.hpp"
#include "bench_common.hpp"
#include "neighbour_list.hpp"

namespace {

using granular::ContactOnset;
using granular::DampingVelocity;
using granular::Error;
using granular::ErrorKind;
using granular::Experiment;
using granular::State;
using granular::World;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Largest eigenvalue of M^-1/2 H M^-1/2 for the current contact network (free
// grains' degrees of freedom; wall particles fixed), by Lanczos with full
// reorthogonalisation (m <= 200 vectors of 2 n_free).
double omega_max_squared(const World& w) {
  const State& s = w.state();
  const int n = s.n_free;
  const double k = w.settings().law.k_n;
  const std::vector<granular::Contact> contacts = w.contacts();
  if (contacts.empty()) return 0.0;
  Eigen::ArrayXd inv_sqrt_m = s.mass.head(n).sqrt().inverse();
  auto apply = [&](const Eigen::VectorXd& u, Eigen::VectorXd& out) {
    out.setZero(2 * n);
    for (const auto& c : contacts) {
      const double r = std::hypot(c.branch_x, c.branch_y);
      const double t = r > 0 ? k * c.overlap / r : 0.0;  // tangential (negative) stiffness
      const double nx = c.nx, ny = c.ny;
      // B = k n n^T - t (I - n n^T)
      const double bxx = k * nx * nx - t * (1 - nx * nx), byy = k * ny * ny - t * (1 - ny * ny);
      const double bxy = (k + t) * nx * ny;
      const int i = c.i, j = c.j;
      double ux = u[2 * i] * inv_sqrt_m[i], uy = u[2 * i + 1] * inv_sqrt_m[i];
      if (j < n) ux -= u[2 * j] * inv_sqrt_m[j], uy -= u[2 * j + 1] * inv_sqrt_m[j];
      const double gx = bxx * ux + bxy * uy, gy = bxy * ux + byy * uy;
      out[2 * i] += gx * inv_sqrt_m[i];
      out[2 * i + 1] += gy * inv_sqrt_m[i];
      if (j < n) out[2 * j] -= gx * inv_sqrt_m[j], out[2 * j + 1] -= gy * inv_sqrt_m[j];
    }
  };
  const int dim = 2 * n, m = std::min(200, dim);
  std::vector<Eigen::VectorXd> q;
  std::mt19937_64 gen(5);
  std::normal_distribution<double> g;
  Eigen::VectorXd v(dim), wv;
  for (int i = 0; i < dim; ++i) v[i] = g(gen);
  v.normalize();
  std::vector<double> alpha, beta;
  for (int it = 0; it < m; ++it) {
    q.push_back(v);
    apply(v, wv);
    const double a = v.dot(wv);
    alpha.push_back(a);
    for (const auto& qq : q) wv -= qq.dot(wv) * qq;  // full reorthogonalisation
    for (const auto& qq : q) wv -= qq.dot(wv) * qq;
    const double b = wv.norm();
    if (b < 1e-12 || it + 1 == m) break;
    beta.push_back(b);
    v = wv / b;
  }
  const int size = static_cast<int>(alpha.size());
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(size, size);
  for (int i = 0; i < size; ++i) t(i, i) = alpha[i];
  for (int i = 0; i + 1 < size; ++i) t(i, i + 1) = t(i + 1, i) = beta[i];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(t, Eigen::EigenvaluesOnly);
  return es.eigenvalues().maxCoeff();
}

struct Captured {
  std::string preset;
  double nu = 0.0;
  double z = 0.0;
  World world;
  double t_col_min = 0.0;   // t_col of the smallest pair (preset's gamma)
  double pair_bound = 0.0;  // 2 sqrt(m_ij_min / k_n)
  double validated_dt = 0.0;  // what scene validation allows at the preset's gamma (stability_bound)
  double heaviest_t_col = 0.0;
  double omega_max = 0.0;   // of the relaxed state
};

std::vector<Captured> capture(const std::string& preset, const std::vector<double>& targets) {
  Experiment e(granular::load_preset(preset));
  std::vector<Captured> out;
  std::vector<bool> taken(targets.size(), false);
  const auto& st = e.stability();
  const auto t0 = std::chrono::steady_clock::now();
  auto observer = [&](const granular::Measurement& m, const World& w) {
    for (std::size_t k = 0; k < targets.size(); ++k)
      if (!taken[k] && std::abs(m.nu - targets[k]) < 1e-6) {
        taken[k] = true;
        Captured c{preset, m.nu, m.z, w, st.t_col_smallest, 2.0 * std::sqrt(st.m_ij_min / w.settings().law.k_n),
                   st.dt_max, st.t_col_heaviest, 0.0};
        c.omega_max = std::sqrt(omega_max_squared(w));
        out.push_back(std::move(c));
      }
  };
  while (!e.done() && out.size() < targets.size()) e.advance(100000, observer);
  std::printf("[capture] %s: %zu states in %.1f s (dt %.4g, t_col,min %.4g, 2 sqrt(m_ij,min/k) %.4g, "
              "validated dt_max %.4g)\n",
              preset.c_str(), out.size(), seconds_since(t0), e.world().settings().dt, st.t_col_smallest,
              2.0 * std::sqrt(st.m_ij_min), st.dt_max);
  return out;
}

struct Outcome {
  bool failed = false;        // the guard threw, or a bad step went undetected
  std::string kind = "none";  // nan, energy, wall; undetected:<kind>
  long long detect = -1;      // steps after the change at which the guard threw
  long long first_bad = -1;   // first step the independent check saw as bad
  std::string bad_kind;
  std::string message;
  double max_rise = 1.0;  // largest E / E_min seen (E_min the least E before)
};

std::string classify(const std::string& msg) {
  if (msg.find("NaN") != std::string::npos) return "nan";
  if (msg.find("through the") != std::string::npos) return "wall";
  if (msg.find("energy") != std::string::npos) return "energy";
  return "other";
}

// The independent check of one completed (or interrupted) step. Energy: no work
// is done during a trial and the dashpots only take energy, so E rising 10% above
// its least value since the change is already wrong.
std::string bad_now(const World& w, double e_min) {
  const State& s = w.state();
  const int n = s.n_free;
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(s.vx[i]) || !std::isfinite(s.vy[i]))
      return "nan";
  if (!w.box().periodic_y)
    for (int i = 0; i < n; ++i)
      if (s.y[i] < w.box().y_bottom || s.y[i] > w.box().y_top) return "wall";
  if (w.ledger().total() > 1.1 * e_min + 1e-9 * (n + 1)) return "energy";
  return "";
}

Outcome trial(const World& base, const std::function<void(World&)>& change, long long steps) {
  World w = base;
  change(w);
  double e_min = w.ledger().total();
  Outcome o;
  for (long long k = 1; k <= steps; ++k) {
    bool threw = false;
    try {
      w.step();
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::Divergence) throw;
      threw = true;
      o.failed = true;
      o.detect = k;
      o.message = e.what();
      o.kind = classify(o.message);
    }
    if (o.first_bad < 0) {
      const std::string b = bad_now(w, e_min);
      if (!b.empty()) o.first_bad = k, o.bad_kind = b;
    }
    if (threw) return o;
    o.max_rise = std::max(o.max_rise, w.ledger().total() / e_min);
    e_min = std::min(e_min, w.ledger().total());
    // A bad state the guard has not reported after 200 more steps is undetected
    // (energy: only once it is more than a fluctuation, 4 x E_min).
    if (o.first_bad >= 0 && k - o.first_bad > 200 &&
        (o.bad_kind != "energy" || w.ledger().total() > 4.0 * e_min + 1e-9 * (w.state().n_free + 1))) {
      o.failed = true;
      o.kind = "undetected:" + o.bad_kind;
      return o;
    }
  }
  return o;
}

struct Envelope {
  double last_stable = 0.0, first_unstable = 0.0;
  Outcome at_unstable;  // the outcome at first_unstable
  int trials = 0;
  bool found = false;
};

// Scan x = start * ratio^k up to x_max; then bisect (geometrically) to rel_tol.
Envelope find_envelope(const std::function<Outcome(double)>& run, double start, double x_max, double rel_tol) {
  Envelope env;
  double lo = 0.0, x = start;
  Outcome bad;
  for (; x <= x_max * 1.0000001; x *= 1.25) {
    const Outcome o = run(x);
    ++env.trials;
    if (o.failed) {
      bad = o;
      env.found = true;
      break;
    }
    lo = x;
  }
  if (!env.found) {
    env.last_stable = lo;
    return env;
  }
  double hi = x;
  if (lo == 0.0) lo = 0.0;  // even the first value failed: report it as is
  while (lo > 0.0 && hi / lo > 1.0 + rel_tol) {
    const double mid = std::sqrt(lo * hi);
    const Outcome o = run(mid);
    ++env.trials;
    if (o.failed) hi = mid, bad = o;
    else lo = mid;
  }
  env.last_stable = lo;
  env.first_unstable = hi;
  env.at_unstable = bad;
  return env;
}

const char* scheme_name(DampingVelocity d) { return granular::to_string(d); }

struct Row {
  std::string preset, parameter, damping, conditions;
  double nu = 0, z = 0;
  double scale = 1.0;  // the unit of the scaled columns
  std::string unit;
  Envelope env;
  double harmonic = 0.0;  // dt only: 2/omega_max of the relaxed state, in the scaled unit
};

std::string csv_quote(std::string s) {
  for (char& c : s)
    if (c == '"' || c == '\n') c = '\'';
  return "\"" + s + "\"";
}

void write_row(std::FILE* f, const Row& r, const std::string& machine) {
  const Outcome& o = r.env.at_unstable;
  const long long lag = o.detect >= 0 && o.first_bad >= 0 ? o.detect - o.first_bad : 0;
  std::fprintf(f, "%s,%.4f,%.3f,%s,%s,%s,%.6g,%.6g,%s,%.6g,%.6g,%.6g,%s,%lld,%lld,%lld,%d,%s,%s\n", r.preset.c_str(),
               r.nu, r.z, r.parameter.c_str(), csv_quote(r.damping).c_str(), csv_quote(r.conditions).c_str(),
               r.env.last_stable, r.env.found ? r.env.first_unstable : NAN, r.unit.c_str(), r.env.last_stable / r.scale,
               r.env.found ? r.env.first_unstable / r.scale : NAN, r.harmonic, r.env.found ? o.kind.c_str() : "none",
               o.detect, o.first_bad, lag, r.env.trials, csv_quote(machine).c_str(),
               csv_quote(o.message.substr(0, 300)).c_str());
  std::fflush(f);
}

void print_row(const Row& r) {
  const Outcome& o = r.env.at_unstable;
  if (r.env.found)
    std::printf("  %-8s %-10s %-34s stable <= %-10.4g unstable >= %-10.4g (%.4g / %.4g %s) %-8s detect %lld (bad %lld)\n",
                r.parameter.c_str(), r.damping.c_str(), r.conditions.c_str(), r.env.last_stable, r.env.first_unstable,
                r.env.last_stable / r.scale, r.env.first_unstable / r.scale, r.unit.c_str(), o.kind.c_str(), o.detect,
                o.first_bad);
  else
    std::printf("  %-8s %-10s %-34s stable up to %.4g (%.4g %s): no failure found\n", r.parameter.c_str(),
                r.damping.c_str(), r.conditions.c_str(), r.env.last_stable, r.env.last_stable / r.scale,
                r.unit.c_str());
  std::fflush(stdout);
}

long long trial_steps(const Captured& c, long long steps, double dt) {
  return std::max<long long>(steps, std::llround(20.0 * c.heaviest_t_col / dt));
}

void envelope_of(const Captured& c, long long steps, bool quick, std::FILE* f, const std::string& machine) {
  const World& base = c.world;
  const double dt0 = base.settings().dt, g0 = base.settings().law.gamma_n;
  const DampingVelocity d0 = base.settings().damping;
  std::printf("[envelope] %s nu = %.3f (Z = %.2f): 2/omega_max = %.4g = %.3f x 2 sqrt(m_ij,min/k_n)\n",
              c.preset.c_str(), c.nu, c.z, 2.0 / c.omega_max, 2.0 / c.omega_max / c.pair_bound);
  std::vector<DampingVelocity> schemes = {DampingVelocity::HalfStep};
  if (!quick) schemes.push_back(DampingVelocity::Predicted), schemes.push_back(DampingVelocity::Corrected);
  auto emit = [&](Row& r) {
    r.preset = c.preset, r.nu = c.nu, r.z = c.z;
    print_row(r);
    write_row(f, r, machine);
  };
  char cond[128];
  // Contacts integrated from their crossing: only a dashpot sees the onset, and
  // only the schemes that claim second order with it.
  std::vector<DampingVelocity> crossing = {DampingVelocity::Corrected};
  if (!quick) crossing.insert(crossing.begin(), DampingVelocity::Predicted);
  auto label = [](DampingVelocity d, ContactOnset o) {
    return o == ContactOnset::Crossing ? std::string(scheme_name(d)) + ", crossing onset" : std::string(scheme_name(d));
  };
  auto dt_row = [&](DampingVelocity d, ContactOnset onset, double g) {
    Row r;
    r.parameter = "dt", r.damping = label(d, onset), r.unit = "x 2sqrt(m_ij_min/k_n)", r.scale = c.pair_bound;
    std::snprintf(cond, sizeof cond, "gamma_n = %g", g);
    r.conditions = cond;
    r.harmonic = 2.0 / c.omega_max / c.pair_bound;
    r.env = find_envelope(
        [&](double dt) {
          return trial(base,
                       [&](World& w) {
                         w.set_dt(dt), w.set_gamma(g), w.set_damping_velocity(d), w.set_contact_onset(onset);
                       },
                       std::max<long long>(steps, 4000));
        },
        0.25 * c.pair_bound, 4.0 * c.pair_bound, 0.01);
    emit(r);
    // The same in units of t_col of the smallest pair.
    Row t = r;
    t.parameter = "dt/t_col", t.unit = "x t_col_min", t.scale = c.t_col_min, t.harmonic = 2.0 / c.omega_max / c.t_col_min;
    write_row(f, t, machine);
  };
  // dt, undamped and damped.
  for (DampingVelocity d : schemes)
    for (double g : {0.0, g0}) {
      if (g == 0.0 && d != DampingVelocity::HalfStep) continue;  // without a dashpot the schemes are one
      dt_row(d, ContactOnset::Step, g);
    }
  // Each crossing row beside its scheme's step-onset row, so that the onset alone differs.
  if (g0 != 0.0)
    for (DampingVelocity d : crossing) {
      if (std::find(schemes.begin(), schemes.end(), d) == schemes.end()) dt_row(d, ContactOnset::Step, g0);
      dt_row(d, ContactOnset::Crossing, g0);
    }
  // gamma at the preset's dt.
  for (DampingVelocity d : schemes) {
    Row r;
    r.parameter = "gamma_n", r.damping = scheme_name(d), r.unit = "gamma_n dt", r.scale = 1.0 / dt0;
    std::snprintf(cond, sizeof cond, "dt = %.4g", dt0);
    r.conditions = cond;
    r.env = find_envelope(
        [&](double g) {
          return trial(base, [&](World& w) { w.set_gamma(g), w.set_damping_velocity(d); }, trial_steps(c, steps, dt0));
        },
        std::max(g0, 1.0), 1000.0 / dt0, 0.01);
    emit(r);
  }
  // Wall jump (mean diameters), at the preset's dt and gamma.
  {
    Row r;
    r.parameter = "jump", r.damping = scheme_name(d0), r.unit = "x0 (mean diameters)", r.scale = 1.0;
    std::snprintf(cond, sizeof cond, "dt = %.4g, gamma_n = %g", dt0, g0);
    r.conditions = cond;
    r.env = find_envelope(
        [&](double d) {
          return trial(base, [&](World& w) { w.move_top_wall(w.box().y_top - d); }, trial_steps(c, steps, dt0));
        },
        0.02, 0.9 * base.box().packing_height(), 0.02);
    emit(r);
    // The same as a step in nu from this state.
    const double area = std::acos(-1.0) * base.state().radius.head(base.state().n_free).square().sum();
    const double h = base.box().packing_height(), wdt = base.box().width;
    auto dnu = [&](double d) { return area / (wdt * (h - d)) - area / (wdt * h); };
    Row n = r;
    n.parameter = "jump_nu", n.unit = "step in nu";
    n.env.last_stable = dnu(r.env.last_stable);
    n.env.first_unstable = dnu(r.env.first_unstable);
    write_row(f, n, machine);
  }
  // The bound scene validation enforces, for each damping velocity (and onset):
  // a long trial (5 x S steps) just below it must stay stable.
  std::vector<std::pair<DampingVelocity, ContactOnset>> validated;
  for (DampingVelocity d : schemes) validated.emplace_back(d, ContactOnset::Step);
  if (g0 != 0.0)
    for (DampingVelocity d : crossing) validated.emplace_back(d, ContactOnset::Crossing);
  for (const auto& [d, onset] : validated) {
    const double m_ij_min = std::pow(c.pair_bound / 2.0, 2) * base.settings().law.k_n;
    const double dt = 0.999 * granular::stability_bound(base.settings().law.k_n, g0, m_ij_min, d);
    Row r;
    r.parameter = "validated", r.damping = label(d, onset), r.unit = "x 2sqrt(m_ij_min/k_n)", r.scale = c.pair_bound;
    std::snprintf(cond, sizeof cond, "dt = 0.999 dt_max = %.4g, gamma_n = %g, %lld steps", dt, g0, 5 * steps);
    r.conditions = cond;
    const DampingVelocity dv = d;
    const ContactOnset on = onset;
    const Outcome o = trial(base, [&](World& w) { w.set_dt(dt), w.set_damping_velocity(dv), w.set_contact_onset(on); },
                            5 * steps);
    std::snprintf(cond, sizeof cond, "dt = 0.999 dt_max = %.4g, gamma_n = %g, %lld steps, max E/E_min %.4f", dt, g0,
                  5 * steps, o.max_rise);
    r.conditions = cond;
    r.env.trials = 1;
    r.env.found = o.failed;
    r.env.last_stable = o.failed ? 0.0 : dt;
    r.env.first_unstable = o.failed ? dt : NAN;
    r.env.at_unstable = o;
    emit(r);
  }
  // Initial overlaps: affine strain without relaxation, at the preset dt and at
  // the largest dt scene validation allows.
  for (double dt : {dt0, c.validated_dt * 0.999}) {
    Row r;
    r.parameter = "strain", r.damping = scheme_name(d0), r.unit = "strain", r.scale = 1.0;
    std::snprintf(cond, sizeof cond, "dt = %.4g (%.3f x 2sqrt(m/k)), gamma_n = %g", dt, dt / c.pair_bound, g0);
    r.conditions = cond;
    r.env = find_envelope(
        [&](double eps) {
          return trial(base, [&](World& w) { w.set_dt(dt), w.scale_affine(1.0, 1.0 - eps); }, trial_steps(c, steps, dt));
        },
        0.005, 0.6, 0.02);
    emit(r);
  }
}

// The preset's whole sweep run at 0.999 x the largest dt validation accepts, for
// each damping velocity: it must finish, and E must never rise much above its
// least value since the last wall move (the guard allows (1 + tol), tol <= 1).
void sweep_at_bound(const std::string& preset, std::FILE* f, const std::string& machine) {
  for (DampingVelocity d : {DampingVelocity::HalfStep, DampingVelocity::Predicted, DampingVelocity::Corrected}) {
    granular::Settings s = granular::load_preset(preset, {std::string("time.damping_velocity=\"") + scheme_name(d) + "\""});
    const granular::InitialScene scene = granular::build_scene(s);
    const double dt = 0.999 * scene.stability.dt_max;
    s.time.dt = dt;
    const auto t0 = std::chrono::steady_clock::now();
    Experiment e(s);
    double e_min = e.world().ledger().total(), w_seen = e.world().ledger().external_work, max_rise = 1.0;
    std::string failure;
    try {
      while (!e.done()) {
        e.advance(1);
        const auto& l = e.world().ledger();
        if (l.external_work != w_seen) w_seen = l.external_work, e_min = l.total();
        max_rise = std::max(max_rise, l.total() / e_min);
        e_min = std::min(e_min, l.total());
      }
    } catch (const Error& err) {
      failure = err.what();
    }
    const granular::NuCEstimate nu_c = granular::estimate_nu_c(e.rows());
    std::printf("[sweep] %s at dt = 0.999 dt_max = %.4g (%s, %.3f x 2sqrt(m/k)): %s after %lld steps, %zu rows, "
                "max E/E_min since a wall move %.4f, nu_c %.4f, %.1f s\n",
                preset.c_str(), dt, scheme_name(d), dt / scene.stability.pair_bound,
                failure.empty() ? "finished" : "FAILED", e.world().steps(), e.rows().size(), max_rise, nu_c.nu_c,
                seconds_since(t0));
    if (!failure.empty()) std::printf("    %.300s\n", failure.c_str());
    std::fprintf(f, "%s,,,sweep_at_bound,%s,%s,%.6g,%s,x 2sqrt(m_ij_min/k_n),%.6g,%s,,%s,,,,1,%s,%s\n", preset.c_str(),
                 scheme_name(d), csv_quote("whole sweep, max E/E_min " + std::to_string(max_rise)).c_str(),
                 failure.empty() ? dt : 0.0, failure.empty() ? "nan" : std::to_string(dt).c_str(),
                 failure.empty() ? dt / scene.stability.pair_bound : 0.0,
                 failure.empty() ? "nan" : std::to_string(dt / scene.stability.pair_bound).c_str(),
                 failure.empty() ? "none" : classify(failure).c_str(), csv_quote(machine).c_str(),
                 csv_quote(failure.substr(0, 300)).c_str());
    std::fflush(f);
  }
}

// ---- long runs ------------------------------------------------------------

int long_runs(long long steps, const std::vector<double>& dt_factors, const std::string& csv,
              const std::string& machine) {
  std::vector<Captured> states = capture("seed", {0.85});
  if (states.empty()) return 1;
  const Captured& c = states[0];
  std::FILE* f = std::fopen(csv.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "bench_stability: cannot write %s\n", csv.c_str());
    return 4;
  }
  std::fprintf(f, "run,gamma_n,dt,dt_over_pair_bound,steps,seconds,E0,max_rel_dev,first_tenth_mean_rel,"
                  "last_tenth_mean_rel,gross_work,max_abs_residual_over_gross_work,final_residual_over_gross_work,"
                  "list_builds,machine\n");
  // gamma = 0: heat the dense packing (mean kinetic energy 1e-3 per grain: contacts
  // open and close) and let it run, at the preset's dt and just below the bound
  // scene validation sets for gamma = 0.
  const double k_n = c.world.settings().law.k_n;
  const double m_ij_min = std::pow(c.pair_bound / 2.0, 2) * k_n;
  std::vector<double> dts = {c.world.settings().dt, 0.999 * granular::stability_bound(k_n, 0.0, m_ij_min)};
  if (!dt_factors.empty()) {
    dts.clear();
    for (double x : dt_factors) dts.push_back(x * c.pair_bound);
  }
  for (double dt : dts) {
    World w = c.world;
    State s = w.state();
    std::mt19937_64 gen(17);
    std::normal_distribution<double> g;
    for (int i = 0; i < s.n_free; ++i) s.vx[i] = g(gen), s.vy[i] = g(gen);
    double ke = 0.0;
    for (int i = 0; i < s.n_free; ++i) ke += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    const double scale = std::sqrt(1e-3 * s.n_free / ke);
    s.vx.head(s.n_free) *= scale;
    s.vy.head(s.n_free) *= scale;
    granular::WorldSettings ws = w.settings();
    ws.law.gamma_n = 0.0;
    ws.dt = dt;
    World run(s, w.box(), ws);
    const double e0 = run.ledger().total();
    const long long tenth = steps / 10;
    double max_dev = 0.0, first = 0.0, last = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    std::string tenths, failure;
    long long k = 1;
    for (; k <= steps; ++k) {
      try {
        run.step();
      } catch (const Error& e) {
        failure = e.what();
        break;
      }
      const double e = run.ledger().total();
      max_dev = std::max(max_dev, std::abs(e - e0) / e0);
      if (k <= tenth) first += e;
      else if (k > steps - tenth) last += e;
      // The first 8 characters of the deviation's %f text.
      if (k % tenth == 0) tenths += fmt::format(" {:.8}", std::to_string(e / e0 - 1.0));
    }
    const double secs = seconds_since(t0);
    first = first / tenth / e0 - 1.0, last = last / tenth / e0 - 1.0;
    if (!failure.empty()) first = last = NAN;  // the tenths were not all run
    if (!failure.empty())
      std::printf("[long] gamma = 0, dt = %.4g (%.3f x 2sqrt(m/k)): DIVERGED at step %lld of %lld (max |E-E0|/E0 "
                  "%.3e before): %.200s\n",
                  dt, dt / c.pair_bound, k, steps, max_dev, failure.c_str());
    else
      std::printf("[long] gamma = 0, dt = %.4g (%.3f x 2sqrt(m/k)), %lld steps in %.1f s: max |E-E0|/E0 %.3e, "
                  "mean of first tenth %+.3e, last tenth %+.3e, %lld list builds; E/E0 - 1 at each tenth:%s\n",
                  dt, dt / c.pair_bound, steps, secs, max_dev, first, last, run.neighbours().builds(), tenths.c_str());
    std::fprintf(f, "undamped,0,%.6g,%.4f,%lld,%.3f,%.6g,%.4e,%.4e,%.4e,,,,%lld,%s\n", dt, dt / c.pair_bound,
                 failure.empty() ? steps : -k, secs, e0, max_dev, first, last, run.neighbours().builds(),
                 csv_quote(machine).c_str());
    std::fflush(f);
  }
  // gamma = preset's: cycles of affine compression by 1% and expansion back, each
  // followed by 2000 steps, until `steps` steps have run.
  std::vector<double> damped_dts = {c.world.settings().dt, c.validated_dt * 0.999};
  if (!dt_factors.empty()) damped_dts = dts;
  for (ContactOnset onset : {ContactOnset::Step, ContactOnset::Crossing}) {
    for (double dt : damped_dts) {
      World w = c.world;
      w.set_dt(dt);
      const bool crossing = onset == ContactOnset::Crossing;
      if (crossing) w.set_damping_velocity(DampingVelocity::Corrected), w.set_contact_onset(onset);
      const double w_start = w.ledger().external_work, r_start = w.ledger().residual();
      double gross = 0.0, max_res = 0.0;
      const auto t0 = std::chrono::steady_clock::now();
      long long k = 0;
      for (int cycle = 0; k < steps; ++cycle) {
        const double before = w.ledger().external_work;
        w.scale_affine(1.0, cycle % 2 == 0 ? 0.99 : 1.0 / 0.99);
        gross += std::abs(w.ledger().external_work - before);
        try {
          for (int j = 0; j < 2000 && k < steps; ++j, ++k) {
            w.step();
            max_res = std::max(max_res, std::abs(w.ledger().residual() - r_start));
          }
        } catch (const Error& e) {
          std::printf("[long] gamma = %g, dt = %.4g: DIVERGED at step %lld: %.200s\n", w.settings().law.gamma_n, dt, k,
                      e.what());
          break;
        }
      }
      const double secs = seconds_since(t0);
      const double fin = std::abs(w.ledger().residual() - r_start);
      std::printf("[long] gamma = %g, dt = %.4g (%.3f x 2sqrt(m/k)), %lld steps, cyclic 1%% strain%s, in %.1f s: "
                  "gross work %.4g (net %.3g), max |residual| / gross work %.3e, final %.3e (beta dt = %.3e)\n",
                  w.settings().law.gamma_n, dt, dt / c.pair_bound, steps, crossing ? ", corrected, crossing onset" : "",
                  secs, gross,
                  w.ledger().external_work - w_start, max_res / gross, fin / gross, 0.5 * w.settings().law.gamma_n * dt);
      std::fprintf(f, "%s,%g,%.6g,%.4f,%lld,%.3f,,,,,%.6g,%.4e,%.4e,%lld,%s\n",
                   crossing ? "damped_cyclic_crossing" : "damped_cyclic", w.settings().law.gamma_n, dt,
                   dt / c.pair_bound, steps, secs, gross, max_res / gross, fin / gross, w.neighbours().builds(),
                   csv_quote(machine).c_str());
      std::fflush(f);
    }
  }
  std::fclose(f);
  return 0;
}

}  // namespace

// --trace PRESET NU PARAMETER VALUE: E_k + E_p, E_min and the guard's verdict
// every step of one trial (parameter: dt (in units of 2 sqrt(m_ij,min/k_n)), dt0
// (the same with gamma_n = 0), gamma, jump, strain), to see how a failure starts.
int trace(const std::string& preset, double nu, const std::string& parameter, double value, long long steps) {
  std::vector<Captured> states = capture(preset, {nu});
  if (states.empty()) return 1;
  World w = states[0].world;
  if (parameter == "dt") w.set_dt(value * states[0].pair_bound);
  else if (parameter == "dt0") w.set_dt(value * states[0].pair_bound), w.set_gamma(0.0);
  else if (parameter == "gamma") w.set_gamma(value);
  else if (parameter == "jump") w.move_top_wall(w.box().y_top - value);
  else if (parameter == "strain") w.scale_affine(1.0, 1.0 - value);
  else return 1;
  double e_min = w.ledger().total();
  std::printf("step,E,E_over_Emin,E_k,dissipated\n");
  for (long long k = 1; k <= steps; ++k) {
    try {
      w.step();
    } catch (const Error& e) {
      std::printf("# step %lld: %s\n", k, e.what());
      return 0;
    }
    const double e = w.ledger().total();
    e_min = std::min(e_min, e);
    std::printf("%lld,%.6e,%.4f,%.4e,%.6e\n", k, e, e / e_min, w.ledger().kinetic, w.ledger().dissipated);
  }
  return 0;
}

int main(int argc, char** argv) {
  std::string csv;
  std::vector<std::string> presets;
  long long steps = 4000, long_steps = 10'000'000;
  std::vector<double> long_dts;
  bool quick = false, long_mode = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--preset") && i + 1 < argc) presets.push_back(argv[++i]);
    else if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) steps = std::atoll(argv[++i]);
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--trace") && i + 4 < argc) {
      const std::string p = argv[i + 1], par = argv[i + 3];
      return trace(p, std::atof(argv[i + 2]), par, std::atof(argv[i + 4]), steps);
    }
    else if (!std::strcmp(argv[i], "--long-dt") && i + 1 < argc) long_dts.push_back(std::atof(argv[++i]));
    else if (!std::strcmp(argv[i], "--long")) {
      long_mode = true;
      if (i + 1 < argc && argv[i + 1][0] != '-') long_steps = std::atoll(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: bench_stability [--csv PATH] [--preset NAME]... [--steps S] [--quick]\n"
                   "       bench_stability --long [STEPS] [--long-dt X]... [--csv PATH]\n"
                   "       bench_stability [--steps S] --trace PRESET NU dt|dt0|gamma|jump|strain VALUE\n");
      return 1;
    }
  }
  const std::string machine = granular::bench::machine();
  std::printf("machine: %s\n", machine.c_str());
  if (long_mode) return long_runs(long_steps, long_dts, csv.empty() ? "bench_stability_long.csv" : csv, machine);
  if (csv.empty()) csv = "bench_stability.csv";
  if (presets.empty()) presets = {"seed", "teaching"};
  std::FILE* f = std::fopen(csv.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "bench_stability: cannot write %s\n", csv.c_str());
    return 4;
  }
  std::fprintf(f, "preset,nu,Z,parameter,damping,conditions,last_stable,first_unstable,scaled_unit,"
                  "last_stable_scaled,first_unstable_scaled,harmonic_bound_scaled,failure,detect_step,"
                  "first_bad_step,lag,trials,machine,message\n");
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string& p : presets) {
    const std::vector<double> targets =
        p == "teaching" ? std::vector<double>{0.80, 0.84, 0.88} : std::vector<double>{0.80, 0.85, 0.90};
    for (const Captured& c : capture(p, quick ? std::vector<double>{targets.back()} : targets))
      envelope_of(c, steps, quick, f, machine);
    sweep_at_bound(p, f, machine);
  }
  std::fclose(f);
  std::printf("wrote %s in %.0f s\n", csv.c_str(), seconds_since(t0));
  return 0;
}
