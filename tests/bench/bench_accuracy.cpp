// Run time against error (issue 5): what a time step, a damping scheme, a
// relaxation threshold and a relaxation method (dashpot MD or FIRE) cost, and what
// they buy. One thread; every time is the median of repeats where a run is short.
//
//   bench_accuracy [--csv PATH] [--part collisions|sweeps|floor|agreement]... [--quick]
//                  [--max-relax-steps N] [--repeats R]
//
// Parts (all by default; rows of one CSV, column `part`):
//  collisions  e_n of a head-on binary collision against the closed form
//              (collision_closed_form, docs/physics.md) for dt = t_col/10 ... t_col/400,
//              t_col of the seed scene's smallest pair, and each damping scheme. The
//              pairs: the smallest (1:1 with the seed's m_ij,min), the mean 1:1 and
//              0.2:2.19, all at the same dt. In a packing a contact begins and ends
//              anywhere within a step, so the onset is put at eight phases of a step
//              and, dt being no whole fraction of the pair's duration, the end falls
//              anywhere too: e_n_error is the largest |error| over the phases (the
//              dashpot force jumps at delta = 0, a first-order error in every scheme
//              unless onset and end phases match, as the Collision tests arrange),
//              e_n_bias |mean error| (what many contacts add up to). The run time is per unit
//              of simulated time (seconds per t0) of the seed packing at nu = 0.86
//              stepped at that dt and scheme: what the collision's accuracy costs in
//              a real scene.
//  sweeps      Whole seed sweeps (nu 0.75 -> 0.90, through nu_c), timed from the
//              scene to the last row: relaxation threshold 1e-3 ... 1e-10 for the
//              dashpot (each scheme) and FIRE; dt_fraction 0.05 ... 0.005 at 1e-6.
//              Errors against a converged reference sweep: FIRE at the smallest dt
//              (t_col/400) and threshold 1e-12, where every relaxed state is force-
//              balanced (max |F| in the CSV): |nu_c - nu_c,ref| (estimate_nu_c,
//              combined), and the largest |Z - Z_ref| (contacts per grain), |Z_rf -
//              Z_rf,ref| and |P - P_ref| (mean wall pressure) over the grid. The
//              dashpot's self-convergence is given too, against its own sweep at the
//              tightest threshold that finished (columns *_self). A dashpot sweep
//              whose relaxation does not reach the threshold within
//              --max-relax-steps (default 2e7 per state) is recorded with its status
//              and the time spent.
//  floor       The noise floor of a seed sweep: FIRE (1e-10) and the dashpot (1e-6)
//              with dt_fraction 0.02 changed by 0.25 - 0.5%, against dt_fraction
//              0.02: one 100-grain sweep is one sample of a chaotic trajectory, and
//              errors below this floor say nothing about accuracy.
//  agreement   The seed's and the teaching scene's own sweeps (nu 0.75 -> 0.90 and
//              0.78 -> 0.88) with the dashpot (1e-6, the default) and with FIRE
//              (1e-6 and 1e-10): times, and the agreement in nu_c, Z, Z_rf and P
//              with the dashpot's sweep (the err_* columns).
//
// tests/bench/plot_accuracy.py draws the fronts from the CSV.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "granular/contact_law.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/fire.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"

namespace {

using namespace granular;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// ------------------------------------------------------------------ CSV

struct Row {
  std::string part, preset, method, scheme, pair;
  double dt_fraction = NAN, threshold = NAN;
  int repeats = 0;
  double time_s = NAN, time_per_sim = NAN;
  long long steps = 0;
  double value = NAN, exact = NAN, error = NAN, bias = NAN;  // collisions: e_n
  double nu_c = NAN, err_nu_c = NAN, err_z = NAN, err_z_rf = NAN, err_p = NAN;
  double err_z_above = NAN, err_p_above = NAN;  // over nu >= both nu_c + 0.02 (the jammed states)
  double err_nu_c_self = NAN, err_z_self = NAN, err_p_self = NAN;
  double max_force = NAN;
  std::string status = "ok";
};

const char* kHeader =
    "part,preset,method,scheme,pair,dt_fraction,threshold,repeats,time_s,time_per_sim_time,steps,"
    "e_n,e_n_exact,e_n_error,e_n_bias,nu_c,err_nu_c,err_z,err_z_rf,err_p,err_z_above,err_p_above,err_nu_c_self,"
    "err_z_self,err_p_self,max_force,status";

void write_row(std::FILE* f, const Row& r) {
  std::fprintf(f,
               "%s,%s,%s,%s,%s,%.6g,%.3g,%d,%.6g,%.6g,%lld,%.9g,%.9g,%.4g,%.4g,%.6g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,"
               "%.4g,%.4g,%s\n",
               r.part.c_str(), r.preset.c_str(), r.method.c_str(), r.scheme.c_str(), r.pair.c_str(), r.dt_fraction,
               r.threshold, r.repeats, r.time_s, r.time_per_sim, r.steps, r.value, r.exact, r.error, r.bias, r.nu_c,
               r.err_nu_c, r.err_z, r.err_z_rf, r.err_p, r.err_z_above, r.err_p_above, r.err_nu_c_self, r.err_z_self,
               r.err_p_self, r.max_force, r.status.c_str());
  std::fflush(f);
}

const DampingVelocity kSchemes[] = {DampingVelocity::HalfStep, DampingVelocity::Predicted,
                                    DampingVelocity::Corrected};

// Repeats a timed run while the runs are short: 5 under a second, 3 under ten.
template <class F>
double median_time(F&& run, int max_repeats, int& repeats) {
  std::vector<double> t;
  t.push_back(run());
  const int want = t[0] < 1.0 ? 5 : t[0] < 10.0 ? 3 : 1;
  while (static_cast<int>(t.size()) < std::min(want, max_repeats)) t.push_back(run());
  repeats = static_cast<int>(t.size());
  return bench::median(t);
}

// ------------------------------------------------------------------ collisions

constexpr double kPi = 3.14159265358979323846;

struct PairCase {
  const char* name;
  double m_i, m_j;
};

// e_n of a head-on collision of free grains of masses m_i, m_j in a periodic box:
// -v_n(after) / v_n(before) once apart. The contact begins `phase` into a step.
double restitution(double m_i, double m_j, const ContactLaw& law, DampingVelocity d, double dt, double phase) {
  State s;
  s.resize(2);
  s.n_free = 2;
  const double r_i = 0.5 * std::sqrt(m_i), r_j = 0.5 * std::sqrt(m_j);  // m = (R / 0.5)^2
  const double v0 = 0.1, gap = v0 * (10.0 + phase) * dt;
  const double dist = r_i + r_j + gap;
  s.x[0] = 10.0 + 0.5 * dist, s.x[1] = 10.0 - 0.5 * dist;
  s.y[0] = s.y[1] = 10.0;
  s.vx[0] = -v0 * m_j / (m_i + m_j), s.vx[1] = v0 * m_i / (m_i + m_j);
  s.vy[0] = s.vy[1] = 0.0;
  s.radius[0] = r_i, s.radius[1] = r_j;
  s.mass[0] = m_i, s.mass[1] = m_j;
  s.inv_mass[0] = 1.0 / m_i, s.inv_mass[1] = 1.0 / m_j;
  Box box;
  box.periodic_y = true;
  box.width = box.height = 20.0;
  WorldSettings ws;
  ws.law = law;
  ws.dt = dt;
  ws.damping = d;
  World w(s, box, ws);
  auto vn = [&] { return w.state().vx[0] - w.state().vx[1]; };  // n = +x: grain 0 is to the right
  auto overlap = [&] { return w.state().radius[0] + w.state().radius[1] - (w.state().x[0] - w.state().x[1]); };
  const double before = vn();
  const double t_col = collision_time(law.k_n, law.gamma_n, m_i * m_j / (m_i + m_j));
  bool touched = false;
  for (long long n = 0; n < static_cast<long long>(20.0 * t_col / dt) + 20; ++n) {
    w.step();
    if (overlap() > 0.0) touched = true;
    if (touched && overlap() < 0.0 && vn() > 0.0) {
      w.step();  // apart: the velocity no longer changes
      return -vn() / before;
    }
  }
  return NAN;
}

// Seconds per unit of simulated time of a packing stepped at dt with scheme d.
double packing_cost(const World& packed, DampingVelocity d, double dt, int max_repeats, int& repeats) {
  WorldSettings ws = packed.settings();
  ws.dt = dt;
  ws.damping = d;
  const long long steps = 20000;
  const double t = median_time(
      [&] {
        World w(packed.state(), packed.box(), ws);
        const auto t0 = Clock::now();
        for (long long k = 0; k < steps; ++k) w.step();
        return seconds_since(t0);
      },
      max_repeats, repeats);
  return t / (static_cast<double>(steps) * dt);
}

void collisions(std::FILE* csv, bool quick, int max_repeats) {
  const Settings seed = load_preset("seed");
  Experiment relaxed(load_preset("seed", {"protocol.nu_end=0.86"}));
  while (!relaxed.done()) relaxed.advance(1 << 20);
  const World& packed = relaxed.world();
  const ContactLaw law{seed.contact.k_n, seed.contact.gamma_n, seed.contact.non_attractive};
  const double m_min = 2.0 * relaxed.stability().m_ij_min;  // 1:1 pair with m_ij = m_ij,min
  const double t_col = relaxed.stability().t_col_smallest;
  const PairCase pairs[] = {{"smallest 1:1", m_min, m_min}, {"mean 1:1", 1.0, 1.0}, {"0.2:2.19", 0.2, 2.19}};
  std::vector<int> Ns = quick ? std::vector<int>{10, 50, 400} : std::vector<int>{10, 20, 50, 100, 200, 400};
  std::printf("\n== collisions: e_n error vs dt = t_col/N (t_col = %.6g of the smallest pair, m_ij = %.6g), gamma_n = %g\n",
              t_col, 0.5 * m_min, law.gamma_n);
  std::printf("%-10s %5s  %-14s %10s %10s %10s %10s   %s\n", "scheme", "N", "pair", "e_n (worst)", "exact",
              "max|error|", "|mean err|", "seconds per t0 (seed packing, nu 0.86)");
  for (DampingVelocity d : kSchemes) {
    for (int N : Ns) {
      const double dt = t_col / N;
      int repeats = 0;
      const double cost = packing_cost(packed, d, dt, max_repeats, repeats);
      for (const PairCase& p : pairs) {
        const auto cf = collision_closed_form(law.k_n, law.gamma_n, p.m_i * p.m_j / (p.m_i + p.m_j));
        // Onset phases (q + 1/2) / 8 within a step; the end phase follows from the
        // pair's duration, which is no whole number of steps here.
        double worst = 0.0, at_worst = NAN, sum = 0.0;
        const int phases = 8;
        for (int q = 0; q < phases; ++q) {
          const double e = restitution(p.m_i, p.m_j, law, d, dt, (q + 0.5) / phases);
          const double err = std::abs(e - cf.restitution);
          sum += e - cf.restitution;
          if (!(err <= worst)) worst = err, at_worst = e;
        }
        Row r;
        r.part = "collision";
        r.preset = "seed";
        r.method = "md";
        r.scheme = to_string(d);
        r.pair = p.name;
        r.dt_fraction = 1.0 / N;
        r.repeats = repeats;
        r.time_per_sim = cost;
        r.value = at_worst;
        r.exact = cf.restitution;
        r.error = worst;
        r.bias = std::abs(sum / phases);
        write_row(csv, r);
        std::printf("%-10s %5d  %-14s %10.6f %10.6f %10.3e %10.3e   %.4g\n", to_string(d), N, p.name, at_worst,
                    cf.restitution, worst, r.bias, cost);
      }
    }
  }
}

// ------------------------------------------------------------------ sweeps

struct Sweep {
  std::vector<Measurement> rows;
  double seconds = 0.0;
  int repeats = 0;
  long long steps = 0;
  double max_force = 0.0;  // largest net force on a free grain over the relaxed states
  std::string status = "ok";
  bool complete() const { return status == "ok"; }
};

Sweep run_sweep(const std::string& preset, const std::vector<std::string>& overrides, int max_repeats) {
  Sweep s;
  auto once = [&] {
    s.rows.clear();
    s.max_force = 0.0;
    s.status = "ok";
    const auto t0 = Clock::now();
    try {
      Experiment e(load_preset(preset, overrides));
      while (!e.done())
        e.advance(1 << 22, [&](const Measurement&, const World& w) {
          s.max_force = std::max(s.max_force, FireRelaxation::max_force(w));
        });
      s.rows = e.rows();
      s.steps = e.world().steps();
    } catch (const Error& err) {
      // Not relaxed within max_relax_steps (or diverged): keep the time spent.
      std::string what = err.what();
      s.status = err.kind() == ErrorKind::Relaxation ? "not-relaxed"
                 : err.kind() == ErrorKind::Scene    ? "refused"
                                                     : "error";
      const auto at = what.find("at nu = ");
      if (at != std::string::npos) s.status += "@nu=" + what.substr(at + 8, what.find(' ', at + 8) - at - 8);
    }
    return seconds_since(t0);
  };
  const double first = once();
  if (!s.complete()) {
    s.seconds = first, s.repeats = 1;
    return s;
  }
  bool first_call = true;
  s.seconds = median_time([&] { return first_call ? (first_call = false, first) : once(); }, max_repeats, s.repeats);
  return s;
}

// Largest |a - b| over the grid points both sweeps have (at nu >= nu_min).
double max_diff(const std::vector<Measurement>& a, const std::vector<Measurement>& b,
                const std::function<double(const Measurement&)>& f, double nu_min = -1.0) {
  std::map<long long, const Measurement*> by_k;
  for (const auto& m : b) by_k[m.grid_index] = &m;
  double worst = 0.0;
  int shared = 0;
  for (const auto& m : a) {
    auto it = by_k.find(m.grid_index);
    if (it == by_k.end() || m.nu < nu_min) continue;
    worst = std::max(worst, std::abs(f(m) - f(*it->second)));
    ++shared;
  }
  return shared ? worst : NAN;
}

double pressure(const Measurement& m) { return row_pressure(m, false); }
double nu_c_of(const std::vector<Measurement>& rows) {
  const NuCEstimate e = estimate_nu_c(rows);
  return e.found ? e.nu_c : NAN;
}

void fill_errors(Row& r, const Sweep& s, const Sweep& ref) {
  r.time_s = s.seconds;
  r.repeats = s.repeats;
  r.steps = s.steps;
  r.max_force = s.complete() ? s.max_force : NAN;
  r.status = s.status;
  if (!s.complete()) return;
  r.nu_c = nu_c_of(s.rows);
  r.err_nu_c = std::abs(r.nu_c - nu_c_of(ref.rows));
  r.err_z = max_diff(s.rows, ref.rows, [](const Measurement& m) { return m.z; });
  r.err_z_rf = max_diff(s.rows, ref.rows, [](const Measurement& m) { return m.z_rattler_free; });
  r.err_p = max_diff(s.rows, ref.rows, pressure);
  const double above = std::max(r.nu_c, nu_c_of(ref.rows)) + 0.02;
  if (std::isfinite(above)) {
    r.err_z_above = max_diff(s.rows, ref.rows, [](const Measurement& m) { return m.z; }, above);
    r.err_p_above = max_diff(s.rows, ref.rows, pressure, above);
  }
}

void fill_self(Row& r, const Sweep& s, const Sweep& self) {
  if (!s.complete() || !self.complete()) return;
  r.err_nu_c_self = std::abs(nu_c_of(s.rows) - nu_c_of(self.rows));
  r.err_z_self = max_diff(s.rows, self.rows, [](const Measurement& m) { return m.z; });
  r.err_p_self = max_diff(s.rows, self.rows, pressure);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

void print_sweep(const Row& r) {
  std::printf("%-8s %-10s dt %-7.4g thr %-6.0e %9.3f s (x%d) %10lld steps  nu_c %-7.4f err nu_c %-8.2g Z %-7.2g "
              "Z_rf %-7.2g P %-8.2g above: Z %-7.2g P %-8.2g self: nu_c %-8.2g P %-8.2g |F|max %-7.2g %s\n",
              r.method.c_str(), r.scheme.c_str(), r.dt_fraction, r.threshold, r.time_s, r.repeats, r.steps, r.nu_c,
              r.err_nu_c, r.err_z, r.err_z_rf, r.err_p, r.err_z_above, r.err_p_above, r.err_nu_c_self, r.err_p_self,
              r.max_force, r.status.c_str());
}

void sweeps(std::FILE* csv, bool quick, long long max_relax, int max_repeats) {
  const std::string preset = "seed";
  const std::string cap = "protocol.max_relax_steps=" + std::to_string(max_relax);
  auto settings = [&](const char* method, DampingVelocity d, double dt_fraction, double threshold) {
    return std::vector<std::string>{std::string("protocol.relaxation=") + method, "protocol.rest=kinetic",
                                    std::string("time.damping_velocity=") + to_string(d),
                                    "time.dt_fraction=" + num(dt_fraction),
                                    "protocol.relaxation_threshold=" + num(threshold), cap};
  };
  const double ref_dt = 1.0 / 400, ref_thr = 1e-12;
  std::printf("\n== sweeps (seed, nu 0.75 -> 0.90): reference FIRE, dt = t_col/400, threshold %.0e\n", ref_thr);
  const Sweep ref = run_sweep(preset, settings("fire", DampingVelocity::HalfStep, ref_dt, ref_thr), max_repeats);
  {
    Row r;
    r.part = "reference";
    r.preset = preset;
    r.method = "fire";
    r.scheme = "half-step";
    r.dt_fraction = ref_dt;
    r.threshold = ref_thr;
    fill_errors(r, ref, ref);
    write_row(csv, r);
    print_sweep(r);
  }
  if (!ref.complete()) {
    std::fprintf(stderr, "bench_accuracy: the reference sweep did not finish (%s)\n", ref.status.c_str());
    return;
  }

  std::vector<double> thresholds = quick ? std::vector<double>{1e-3, 1e-6, 1e-8}
                                         : std::vector<double>{1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  const double dt0 = 0.02;
  // Threshold series, each scheme, FIRE and the dashpot. FIRE suspends the dashpot
  // while it relaxes, but the approach to nu_start is the dashpot MD with the
  // scheme, so FIRE's sweeps differ by scheme through their start. FIRE is cheap:
  // it also goes to 1e-12.
  struct Series {
    const char* method;
    DampingVelocity d;
  };
  std::vector<Series> series;
  for (DampingVelocity d : kSchemes) series.push_back({"fire", d});
  for (DampingVelocity d : kSchemes) series.push_back({"dashpot", d});
  for (const Series& se : series) {
    std::vector<std::pair<Row, Sweep>> done;
    std::vector<double> list = thresholds;
    if (std::string(se.method) == "fire" && !quick) list.insert(list.end(), {1e-11, 1e-12});
    for (double thr : list) {
      Sweep s = run_sweep(preset, settings(se.method, se.d, dt0, thr), max_repeats);
      Row r;
      r.part = "threshold";
      r.preset = preset;
      r.method = se.method;
      r.scheme = to_string(se.d);
      r.dt_fraction = dt0;
      r.threshold = thr;
      fill_errors(r, s, ref);
      std::fprintf(stderr, "  %s %s threshold %.0e: %.3g s, %s\n", se.method, to_string(se.d), thr, s.seconds,
                   s.status.c_str());
      done.emplace_back(r, std::move(s));
    }
    // Self-convergence against the tightest threshold that finished.
    const Sweep* tightest = nullptr;
    for (const auto& [r, s] : done)
      if (s.complete()) tightest = &s;
    for (auto& [r, s] : done) {
      if (tightest) fill_self(r, s, *tightest);
      write_row(csv, r);
      print_sweep(r);
    }
  }
  // Time-step series at the default threshold.
  std::vector<double> fractions = quick ? std::vector<double>{0.05, 0.005} : std::vector<double>{0.05, 0.02, 0.01, 0.005};
  for (const Series& se : series) {
    for (double f : fractions) {
      Sweep s = run_sweep(preset, settings(se.method, se.d, f, 1e-6), max_repeats);
      Row r;
      r.part = "dt";
      r.preset = preset;
      r.method = se.method;
      r.scheme = to_string(se.d);
      r.dt_fraction = f;
      r.threshold = 1e-6;
      fill_errors(r, s, ref);
      write_row(csv, r);
      print_sweep(r);
    }
  }
}

// ------------------------------------------------------------------ noise floor

// How far apart two sweeps land that differ by nothing that matters: dt changed
// by 0.25 - 0.5% (the collisions change by 1e-5 in e_n). A jammed packing of 100
// grains is one sample: a sweep's trajectory is chaotic, and any change sends it
// to other, equally valid, relaxed states. Errors below this floor do not measure
// accuracy.
void floor_part(std::FILE* csv, int max_repeats) {
  std::printf("\n== noise floor (seed): sweeps with dt_fraction 0.02 x (1 +- 0.0025, 0.005) against dt_fraction 0.02\n");
  struct Base {
    const char* method;
    double threshold;
  };
  for (const Base b : {Base{"fire", 1e-10}, Base{"dashpot", 1e-6}}) {
    auto overrides = [&](double f) {
      return std::vector<std::string>{std::string("protocol.relaxation=") + b.method, "protocol.rest=kinetic",
                                      "protocol.relaxation_threshold=" + num(b.threshold),
                                      "time.dt_fraction=" + num(f)};
    };
    const Sweep base = run_sweep("seed", overrides(0.02), max_repeats);
    for (double f : {0.0199, 0.01995, 0.02005, 0.0201}) {
      const Sweep s = run_sweep("seed", overrides(f), max_repeats);
      Row r;
      r.part = "floor";
      r.preset = "seed";
      r.method = b.method;
      r.scheme = "half-step";
      r.dt_fraction = f;
      r.threshold = b.threshold;
      fill_errors(r, s, base);
      write_row(csv, r);
      print_sweep(r);
    }
  }
}

// ------------------------------------------------------------------ agreement

// FIRE against the dashpot on a preset's own sweep: times, and the disagreement
// with the dashpot's sweep (the err_* columns measure it against that sweep).
void agreement(std::FILE* csv, int max_repeats) {
  for (const char* preset : {"seed", "teaching"}) {
    std::printf("\n== %s (its own sweep): dashpot vs FIRE, errors = disagreement with the dashpot's sweep\n", preset);
    const Sweep dash = run_sweep(preset, {"protocol.relaxation=dashpot", "protocol.rest=kinetic"}, max_repeats);
    struct Case {
      const char* method;
      double threshold;
    };
    for (const Case c : {Case{"dashpot", 1e-6}, Case{"fire", 1e-6}, Case{"fire", 1e-10}}) {
      const Sweep s = std::string(c.method) == "dashpot"
                          ? dash
                          : run_sweep(preset,
                                      {"protocol.relaxation=fire", "protocol.rest=kinetic",
                                       "protocol.relaxation_threshold=" + num(c.threshold)},
                                      max_repeats);
      Row r;
      r.part = "agreement";
      r.preset = preset;
      r.method = c.method;
      r.scheme = "half-step";
      r.dt_fraction = 0.02;
      r.threshold = c.threshold;
      fill_errors(r, s, dash);
      write_row(csv, r);
      print_sweep(r);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path = "bench_accuracy.csv";
  std::vector<std::string> parts;
  bool quick = false;
  long long max_relax = 20'000'000;
  int max_repeats = 5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv_path = argv[++i];
    else if (!std::strcmp(argv[i], "--part") && i + 1 < argc) parts.push_back(argv[++i]);
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--max-relax-steps") && i + 1 < argc) max_relax = std::atoll(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) max_repeats = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr,
                   "usage: bench_accuracy [--csv PATH] [--part collisions|sweeps|floor|agreement]... [--quick] "
                   "[--max-relax-steps N] [--repeats R]\n");
      return 1;
    }
  }
  if (parts.empty()) parts = {"collisions", "sweeps", "floor", "agreement"};
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "bench_accuracy: cannot write %s\n", csv_path.c_str());
    return 4;
  }
  const std::string machine = bench::machine();
  std::printf("machine: %s\n", machine.c_str());
  std::fprintf(csv, "# bench_accuracy; machine: %s; one engine thread\n%s\n", machine.c_str(), kHeader);
  const auto t0 = Clock::now();
  for (const auto& p : parts) {
    if (p == "collisions") collisions(csv, quick, max_repeats);
    else if (p == "sweeps") sweeps(csv, quick, max_relax, max_repeats);
    else if (p == "floor") floor_part(csv, max_repeats);
    else if (p == "agreement") agreement(csv, max_repeats);
    else {
      std::fprintf(stderr, "bench_accuracy: unknown part '%s' (collisions, sweeps, floor, agreement)\n", p.c_str());
      return 1;
    }
  }
  std::fclose(csv);
  std::printf("\nwrote %s (%.0f s)\n", csv_path.c_str(), seconds_since(t0));
  return 0;
}
