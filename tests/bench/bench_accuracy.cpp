// Run time against error (issue 28): what a relaxation path, a force tolerance and
// a time step cost, and what they buy, on the protocols the program runs. One
// engine thread; a run under a second is timed as the median of --repeats.
// Run time is the process's CPU time: with one engine thread it is the wall time
// on a quiet machine, and a busy neighbour does not inflate it (the teaching
// scene's grid runs for about an hour, too long to keep a machine quiet for).
//
//   bench_accuracy [--csv PATH] [--part front|collisions]... [--scene NAME]...
//                  [--quick] [--repeats R]
//
// Parts (both by default; rows of one CSV, column `part`):
//  front       For the seed's, the teaching and the periodic scene, every
//              combination of relaxation path (dashpot-fire, fire, dashpot), force
//              tolerance (1e-2, 1e-3, 1e-4, 1e-6) and dt fraction (0.05, 0.02, 0.01
//              of t_col of the smallest pair): the whole certified sweep (timed from
//              the scene to its last row), G of its last state as `granular moduli
//              --at-nu` measures it (polished, moduli.hpp), and `granular jam` (the
//              packing at rest at nu_start, then the finder, to dnu = 1e-4). Errors
//              against the scene's reference, its own path at a far tighter force
//              tolerance and a quarter of the default dt (kReference):
//                err_nu_c  |nu_c - nu_c,ref| (estimate_nu_c, combined)
//                err_z_rf  max |Z_rf - Z_rf,ref| over the grid states jammed in both
//                err_p     max |P - P_ref| / P_ref over the same states
//                err_nu_j  |nu_J - nu_J,ref|
//                err_g     |G - G_ref| / G_ref at nu_end (G_pure periodic; between
//                          walls the top wall's shear stiffness per unit length)
//              The jammed-state errors leave out where the onset falls, which
//              err_nu_c measures. Rows `floor`: the reference rerun with dt changed
//              by -0.5 % and +0.5 %, its errors against the reference: one packing's
//              trajectory is chaotic, and an error below this floor says nothing
//              about accuracy. Rows `seed`: the scene's defaults at radii seeds 2 - 4
//              (seed 1 is the grid's default row); row `spread` holds the standard
//              deviation of each quantity over the four seeds (nu_c, nu_J; Z_rf, P and
//              G at nu_end, P and G relative), what one packing's value says about
//              the scene's. The dashpot alone rarely reaches rest near nu_c: its
//              sweeps are capped at kDashpotCap relaxation steps a state, and after
//              one fails at a dt the tighter tolerances at that dt are skipped.
//  collisions  e_n of a head-on binary collision against the closed form
//              (collision_closed_form, docs/physics.md) for dt = t_col/N, N = 25 ... 400,
//              each damping scheme, gamma_n = 1 and 1.5, clamped and not, pairs 1:1
//              and 0.2:2.19. The contact begins at 16 phases of a step, and dt is no
//              whole fraction of the duration, so the end falls anywhere too:
//              e_n_mean_abs is the mean over the phases of |error| / e_n (what a
//              packing's many contacts see), e_n_max the largest, e_n_bias the
//              mean signed error / e_n.
//
// tests/bench/plot_accuracy.py draws the fronts from the CSV; update_readme.py's
// block `accuracy` writes the table.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "granular/contact_law.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/jamming.hpp"
#include "granular/mechanics.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"

namespace {

using namespace granular;
struct CpuClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<CpuClock>;
  static constexpr bool is_steady = true;
  static time_point now() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return time_point(duration(static_cast<rep>(t.tv_sec) * 1000000000 + t.tv_nsec));
  }
};
using Clock = CpuClock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// ------------------------------------------------------------------ CSV

struct Row {
  std::string part, scene, path, scheme, pair, onset;
  double tolerance = NAN, dt_fraction = NAN;
  int seed = 1, repeats = 0;
  double sweep_s = NAN, mechanics_s = NAN, jam_s = NAN;
  long long sweep_steps = 0, jam_steps = 0;
  double nu_c = NAN, z_rf_end = NAN, p_end = NAN, g = NAN, nu_j = NAN;
  double err_nu_c = NAN, err_z_rf = NAN, err_p = NAN, err_g = NAN, err_nu_j = NAN;
  std::string status = "ok";
  // collisions
  double gamma_n = NAN;
  int clamp = 0, n_per_t_col = 0;
  double e_n_exact = NAN, e_n_mean_abs = NAN, e_n_max = NAN, e_n_bias = NAN;
};

const char* kHeader =
    "part,scene,path,tolerance,dt_fraction,seed,repeats,sweep_s,mechanics_s,jam_s,sweep_steps,jam_steps,nu_c,"
    "z_rf_end,p_end,g,nu_j,err_nu_c,err_z_rf,err_p,err_g,err_nu_j,status,scheme,onset,pair,gamma_n,clamp,n_per_t_col,"
    "e_n_exact,e_n_mean_abs,e_n_max,e_n_bias";

void write_row(std::FILE* f, const Row& r) {
  std::fprintf(f,
               "%s,%s,%s,%.3g,%.6g,%d,%d,%.6g,%.6g,%.6g,%lld,%lld,%.8g,%.6g,%.6g,%.6g,%.8g,%.4g,%.4g,%.4g,%.4g,%.4g,"
               "%s,%s,%s,%s,%.3g,%d,%d,%.9g,%.4g,%.4g,%.4g\n",
               r.part.c_str(), r.scene.c_str(), r.path.c_str(), r.tolerance, r.dt_fraction, r.seed, r.repeats,
               r.sweep_s, r.mechanics_s, r.jam_s, r.sweep_steps, r.jam_steps, r.nu_c, r.z_rf_end, r.p_end, r.g,
               r.nu_j, r.err_nu_c, r.err_z_rf, r.err_p, r.err_g, r.err_nu_j, r.status.c_str(), r.scheme.c_str(),
               r.onset.c_str(), r.pair.c_str(), r.gamma_n, r.clamp, r.n_per_t_col, r.e_n_exact, r.e_n_mean_abs, r.e_n_max, r.e_n_bias);
  std::fflush(f);
}

// Repeats a timed run while it is short: up to max_repeats under a second.
template <class F>
double median_time(F&& run, int max_repeats, int& repeats) {
  std::vector<double> t{run()};
  while (t[0] < 1.0 && static_cast<int>(t.size()) < max_repeats) t.push_back(run());
  repeats = static_cast<int>(t.size());
  return bench::median(t);
}

// ------------------------------------------------------------------ front

const char* const kPaths[] = {"dashpot-fire", "fire", "dashpot"};
const double kTolerances[] = {1e-2, 1e-3, 1e-4, 1e-6};
const double kDtFractions[] = {0.05, 0.02, 0.01};
constexpr long long kDashpotCap = 200'000;

// The reference: the scene's own path, dt a quarter of the default, and a force
// tolerance 100 times tighter than the grid's tightest, except where FIRE cannot
// reach it near nu_c within max_relax_steps (the teaching scene's 2000 grains
// stall near 2e-8 at nu = 0.84): there 10 times.
struct Reference {
  double tolerance, dt_fraction;
};
Reference reference_of(const std::string& scene, bool quick) {
  if (quick) return {1e-7, 0.01};
  return {scene == "teaching" ? 1e-7 : 1e-8, 0.005};
}

struct Config {
  std::string path;
  double tolerance, dt_fraction;
  int seed = 1;
};

// What one configuration produced: the sweep's rows, G at its last state, nu_J.
struct Outcome {
  std::vector<Measurement> rows;
  bool periodic = false;
  double force_floor = 1e-6;
  double sweep_s = NAN, mechanics_s = NAN, jam_s = NAN;
  long long sweep_steps = 0, jam_steps = 0;
  int repeats = 0;
  double g = NAN, nu_j = NAN;
  std::string status = "ok";
};

std::vector<std::string> overrides(const Config& c, const Settings& defaults) {
  std::vector<std::string> o = {"protocol.relaxation=" + c.path, "protocol.force_tolerance=" + num(c.tolerance),
                                "time.dt_fraction=" + num(c.dt_fraction),
                                "grains.radii.seed=" + std::to_string(c.seed)};
  if (c.path == "dashpot")
    o.push_back("protocol.max_relax_steps=" + std::to_string(std::min(kDashpotCap, defaults.protocol.max_relax_steps)));
  return o;
}

std::string failure(const Error& err, const char* what) {
  std::string s = std::string(what) + (err.kind() == ErrorKind::Relaxation ? "-not-at-rest" : "-error");
  const std::string text = err.what();
  const auto at = text.find("at nu = ");
  if (at != std::string::npos) s += "@nu=" + text.substr(at + 8, text.find(' ', at + 8) - at - 8);
  return s;
}

double shear_modulus(const Mechanics& m) {
  return m.moduli.periodic ? m.moduli.shear_pure : m.moduli.wall_shear_stiffness;
}

// The sweep, timed to its last row; G of the last state (untimed in the sweep's time).
void run_sweep(const Settings& s, Outcome& out, int max_repeats) {
  Mechanics last;
  bool measured = false;  // once: the repeats only time the sweep
  auto once = [&] {
    out.rows.clear();
    const auto t0 = Clock::now();
    double mechanics = 0.0;
    Experiment e(s);
    const long long last_k = std::llround((s.protocol.nu_end - s.protocol.nu_start) / s.protocol.step);
    while (!e.done())
      e.advance(1 << 20, [&](const Measurement& m, const World& w) {
        if (m.grid_index != last_k || measured) return;
        const auto m0 = Clock::now();
        measured = true;
        try {
          last = measure_mechanics(w);  // as `granular moduli --at-nu nu_end`
        } catch (const Error& err) {
          out.status = failure(err, "moduli");
          measured = false;
        }
        mechanics = seconds_since(m0);
        out.mechanics_s = mechanics;
      });
    out.rows = e.rows();
    out.sweep_steps = e.world().steps();
    return seconds_since(t0) - mechanics;
  };
  out.sweep_s = median_time(once, max_repeats, out.repeats);
  if (measured) out.g = shear_modulus(last);
}

// `granular jam SCENE --threads 1` (jam_command.cpp): the packing at rest at
// nu_start, then the finder over the scene's window in its steps, to dnu = 1e-4.
void run_jam(const Settings& s, Outcome& out, int max_repeats) {
  int repeats = 0;
  auto once = [&] {
    const auto t0 = Clock::now();
    const bench::JamRun r = bench::jam_as_the_command_does(s);
    out.nu_j = r.nu_j;
    out.jam_steps = r.steps;
    return seconds_since(t0);
  };
  out.jam_s = median_time(once, max_repeats, repeats);
}

Outcome run_config(const std::string& scene, const Config& c, int max_repeats) {
  const Settings defaults = load_preset(scene);
  const Settings s = load_preset(scene, overrides(c, defaults));
  Outcome out;
  out.periodic = s.box.boundary == Boundary::Periodic;
  out.force_floor = s.protocol.force_floor;
  const auto t0 = Clock::now();
  try {
    run_sweep(s, out, max_repeats);
  } catch (const Error& err) {
    out.sweep_s = seconds_since(t0);
    out.status = failure(err, "sweep");
    return out;  // its jam starts from the same relaxation, at nu_start
  }
  const auto t1 = Clock::now();
  try {
    run_jam(s, out, max_repeats);
  } catch (const Error& err) {
    out.jam_s = seconds_since(t1);
    out.status = failure(err, "jam");
  }
  return out;
}

double nu_c_of(const Outcome& o) {
  NuCOptions opt;
  opt.periodic = o.periodic;
  const NuCEstimate e = estimate_nu_c(o.rows, opt);
  return e.found ? e.nu_c : NAN;
}

double pressure(const Outcome& o, const Measurement& m) { return row_pressure(m, o.periodic); }

// Largest f(a's row, b's row) over the grid states jammed in both.
double over_jammed(const Outcome& a, const Outcome& b, const std::function<double(const Measurement&, const Measurement&)>& f) {
  std::map<long long, const Measurement*> by_k;
  for (const auto& m : b.rows) by_k[m.grid_index] = &m;
  double worst = NAN;
  for (const auto& m : a.rows) {
    const auto it = by_k.find(m.grid_index);
    if (it == by_k.end() || !is_jammed(m, a.periodic, a.force_floor) || !is_jammed(*it->second, b.periodic, b.force_floor))
      continue;
    const double v = f(m, *it->second);
    worst = std::isnan(worst) ? v : std::max(worst, v);
  }
  return worst;
}

Row row_of(const std::string& part, const std::string& scene, const Config& c, const Outcome& o) {
  Row r;
  r.part = part;
  r.scene = scene;
  r.path = c.path;
  r.tolerance = c.tolerance;
  r.dt_fraction = c.dt_fraction;
  r.seed = c.seed;
  r.repeats = o.repeats;
  r.sweep_s = o.sweep_s, r.mechanics_s = o.mechanics_s, r.jam_s = o.jam_s;
  r.sweep_steps = o.sweep_steps, r.jam_steps = o.jam_steps;
  r.status = o.status;
  r.nu_c = nu_c_of(o);
  if (!o.rows.empty()) {
    r.z_rf_end = o.rows.back().z_rattler_free;
    r.p_end = pressure(o, o.rows.back());
  }
  r.g = o.g;
  r.nu_j = o.nu_j;
  return r;
}

void fill_errors(Row& r, const Outcome& o, const Outcome& ref) {
  if (o.rows.empty()) return;
  r.err_nu_c = std::abs(nu_c_of(o) - nu_c_of(ref));
  r.err_z_rf = over_jammed(o, ref, [](const Measurement& a, const Measurement& b) {
    return std::abs(a.z_rattler_free - b.z_rattler_free);
  });
  r.err_p = over_jammed(o, ref, [&](const Measurement& a, const Measurement& b) {
    return std::abs(pressure(o, a) - pressure(ref, b)) / pressure(ref, b);
  });
  r.err_g = std::abs(o.g - ref.g) / std::abs(ref.g);
  r.err_nu_j = std::abs(o.nu_j - ref.nu_j);
}

void print_row(const Row& r) {
  std::printf("%-9s %-9s %-13s tol %-6.0e dt %-6.4g seed %d  sweep %7.2f s (x%d) jam %7.2f s  nu_c %.4f nu_J %.5f "
              "G %-8.4g | err nu_c %-8.2g Z_rf %-8.2g P %-8.2g G %-8.2g nu_J %-8.2g %s\n",
              r.part.c_str(), r.scene.c_str(), r.path.c_str(), r.tolerance, r.dt_fraction, r.seed, r.sweep_s,
              r.repeats, r.jam_s, r.nu_c, r.nu_j, r.g, r.err_nu_c, r.err_z_rf, r.err_p, r.err_g, r.err_nu_j,
              r.status.c_str());
  std::fflush(stdout);
}

double sd(const std::vector<double>& v) {
  std::vector<double> ok;
  for (double x : v)
    if (std::isfinite(x)) ok.push_back(x);
  if (ok.size() < 2) return NAN;
  double mean = 0.0;
  for (double x : ok) mean += x;
  mean /= ok.size();
  double s = 0.0;
  for (double x : ok) s += (x - mean) * (x - mean);
  return std::sqrt(s / (ok.size() - 1));
}

void front(std::FILE* csv, const std::string& scene, bool quick, int max_repeats) {
  const Settings defaults = load_preset(scene);
  const std::string default_path = to_string(defaults.protocol.relaxation);
  const Reference rs = reference_of(scene, quick);
  std::printf("\n== %s: reference %s, force tolerance %.0e, dt_fraction %g\n", scene.c_str(), default_path.c_str(),
              rs.tolerance, rs.dt_fraction);
  const Config ref_config{default_path, rs.tolerance, rs.dt_fraction};
  const Outcome ref = run_config(scene, ref_config, 1);
  {
    Row r = row_of("reference", scene, ref_config, ref);
    write_row(csv, r);
    print_row(r);
  }
  if (ref.status != "ok") {
    std::fprintf(stderr, "bench_accuracy: %s's reference did not finish (%s)\n", scene.c_str(), ref.status.c_str());
    return;
  }
  // The floor: the reference with dt changed by 0.5 %.
  for (double f : {0.995, 1.005}) {
    const Config c{default_path, rs.tolerance, rs.dt_fraction * f};
    const Outcome o = run_config(scene, c, 1);
    Row r = row_of("floor", scene, c, o);
    fill_errors(r, o, ref);
    write_row(csv, r);
    print_row(r);
  }
  // The grid.
  std::vector<double> tolerances(std::begin(kTolerances), std::end(kTolerances));
  std::vector<double> fractions(std::begin(kDtFractions), std::end(kDtFractions));
  if (quick) tolerances = {1e-2, 1e-4}, fractions = {0.05, 0.02};
  Outcome at_defaults;
  for (const char* path : kPaths) {
    for (double f : fractions) {
      bool failed = false;  // the dashpot at a looser tolerance, at this dt
      for (double tol : tolerances) {
        const Config c{path, tol, f};
        Outcome o;
        if (failed) {
          o.status = "skipped";
        } else {
          o = run_config(scene, c, max_repeats);
          failed = std::string(path) == "dashpot" && o.status != "ok";
        }
        Row r = row_of("grid", scene, c, o);
        fill_errors(r, o, ref);
        write_row(csv, r);
        print_row(r);
        if (c.path == default_path && tol == defaults.protocol.force_tolerance && f == defaults.time.dt_fraction)
          at_defaults = o;
      }
    }
  }
  // One packing against the scene's: the defaults at radii seeds 2 - 4.
  if (quick) return;
  std::vector<double> nu_c, nu_j, z, p, g;
  auto add = [&](const Row& r) {
    nu_c.push_back(r.nu_c), nu_j.push_back(r.nu_j), z.push_back(r.z_rf_end), p.push_back(r.p_end), g.push_back(r.g);
  };
  const Config d{default_path, defaults.protocol.force_tolerance, defaults.time.dt_fraction};
  add(row_of("seed", scene, d, at_defaults));
  for (int seed = 2; seed <= 4; ++seed) {
    Config c = d;
    c.seed = seed;
    const Outcome o = run_config(scene, c, 1);
    const Row r = row_of("seed", scene, c, o);
    write_row(csv, r);
    print_row(r);
    add(r);
  }
  auto mean_of = [](const std::vector<double>& v) {
    double s = 0.0;
    int n = 0;
    for (double x : v)
      if (std::isfinite(x)) s += x, ++n;
    return n ? s / n : NAN;
  };
  Row r;
  r.part = "spread";
  r.scene = scene;
  r.path = default_path;
  r.tolerance = d.tolerance;
  r.dt_fraction = d.dt_fraction;
  r.err_nu_c = sd(nu_c);
  r.err_nu_j = sd(nu_j);
  r.err_z_rf = sd(z);
  r.err_p = sd(p) / mean_of(p);
  r.err_g = sd(g) / std::abs(mean_of(g));
  write_row(csv, r);
  print_row(r);
}

// ------------------------------------------------------------------ collisions

// e_n of a head-on collision of free grains of masses m_i, m_j in a periodic box:
// -v_n(after) / v_n(before) once apart. The contact begins `phase` into a step.
double restitution(double m_i, double m_j, const WorldSettings& ws, double phase) {
  State s;
  s.resize(2);
  s.n_free = 2;
  const double r_i = 0.5 * std::sqrt(m_i), r_j = 0.5 * std::sqrt(m_j);  // m = (R / 0.5)^2
  const double v0 = 0.1, gap = v0 * (10.0 + phase) * ws.dt;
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
  World w(s, box, ws);
  auto vn = [&] { return w.state().vx[0] - w.state().vx[1]; };  // n = +x: grain 0 is to the right
  auto overlap = [&] { return w.state().radius[0] + w.state().radius[1] - (w.state().x[0] - w.state().x[1]); };
  const double before = vn();
  const double t_col = collision_time(ws.law.k_n, ws.law.gamma_n, m_i * m_j / (m_i + m_j));
  bool touched = false;
  for (long long n = 0; n < static_cast<long long>(20.0 * t_col / ws.dt) + 20; ++n) {
    w.step();
    if (overlap() > 0.0) touched = true;
    if (touched && overlap() < 0.0 && vn() > 0.0) {
      w.step();  // apart: the velocity no longer changes
      return -vn() / before;
    }
  }
  return NAN;
}

void collisions(std::FILE* csv, bool quick) {
  struct PairCase {
    const char* name;
    double m_i, m_j;
  };
  const PairCase pairs[] = {{"1:1", 1.0, 1.0}, {"0.2:2.19", 0.2, 2.19}};
  const DampingVelocity schemes[] = {DampingVelocity::HalfStep, DampingVelocity::Predicted, DampingVelocity::Corrected};
  const std::vector<int> Ns = quick ? std::vector<int>{50, 200} : std::vector<int>{25, 50, 100, 200, 400};
  const int phases = quick ? 8 : 16;
  std::printf("\n== collisions: e_n against the closed form, dt = t_col / N of the pair (times 1/1.0173: no whole "
              "number of steps), %d onset phases\n", phases);
  std::printf("%-10s %-9s %-9s %-5s %-6s %5s %12s %12s %12s\n", "scheme", "onset", "pair", "gamma", "clamp", "N",
              "mean|err|/e", "max|err|/e", "bias/e");
  for (ContactOnset onset : {ContactOnset::Step, ContactOnset::Crossing})
    for (DampingVelocity d : schemes)
      for (const PairCase& p : pairs)
        for (double gamma : {1.0, 1.5})
          for (bool clamp : {false, true})
            for (int N : Ns) {
              const auto cf = collision_closed_form(1.0, gamma, p.m_i * p.m_j / (p.m_i + p.m_j));
              const double exact = clamp ? cf.restitution_clamped : cf.restitution;
              WorldSettings ws;
              ws.law = ContactLaw{1.0, gamma, clamp};
              ws.dt = cf.t_col / N / 1.0173;
              ws.damping = d;
              ws.contact_onset = onset;
              double sum_abs = 0.0, worst = 0.0, sum = 0.0;
              for (int q = 0; q < phases; ++q) {
                const double err = (restitution(p.m_i, p.m_j, ws, (q + 0.5) / phases) - exact) / exact;
                sum_abs += std::abs(err), sum += err;
                worst = std::max(worst, std::abs(err));
              }
              Row r;
              r.part = "collision";
              r.scheme = to_string(d);
              r.onset = to_string(onset);
              r.pair = p.name;
              r.gamma_n = gamma;
              r.clamp = clamp;
              r.n_per_t_col = N;
              r.e_n_exact = exact;
              r.e_n_mean_abs = sum_abs / phases;
              r.e_n_max = worst;
              r.e_n_bias = sum / phases;
              write_row(csv, r);
              std::printf("%-10s %-9s %-9s %-5.1f %-6s %5d %12.3e %12.3e %12.3e\n", to_string(d), to_string(onset),
                          p.name, gamma, clamp ? "yes" : "no", N, r.e_n_mean_abs, r.e_n_max, r.e_n_bias);
            }
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path = "bench_accuracy.csv";
  std::vector<std::string> parts, scenes;
  bool quick = false;
  int max_repeats = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv_path = argv[++i];
    else if (!std::strcmp(argv[i], "--part") && i + 1 < argc) parts.push_back(argv[++i]);
    else if (!std::strcmp(argv[i], "--scene") && i + 1 < argc) scenes.push_back(argv[++i]);
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) max_repeats = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr,
                   "usage: bench_accuracy [--csv PATH] [--part front|collisions]... [--scene NAME]... [--quick] "
                   "[--repeats R]\n");
      return 1;
    }
  }
  if (parts.empty()) parts = {"front", "collisions"};
  if (scenes.empty()) scenes = quick ? std::vector<std::string>{"seed", "periodic"}
                                     : std::vector<std::string>{"seed", "teaching", "periodic"};
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "bench_accuracy: cannot write %s\n", csv_path.c_str());
    return 4;
  }
  const std::string machine = bench::machine();
  std::printf("machine: %s\n", machine.c_str());
  std::fprintf(csv, "# bench_accuracy%s; machine: %s; one engine thread\n%s\n", quick ? " --quick" : "",
               machine.c_str(), kHeader);
  const auto t0 = Clock::now();
  for (const auto& p : parts) {
    if (p == "front") {
      for (const auto& scene : scenes) front(csv, scene, quick, max_repeats);
    } else if (p == "collisions") {
      collisions(csv, quick);
    } else {
      std::fprintf(stderr, "bench_accuracy: unknown part '%s' (front, collisions)\n", p.c_str());
      return 1;
    }
  }
  const double total = seconds_since(t0);
  std::fprintf(csv, "# total %.0f s of CPU\n", total);
  std::fclose(csv);
  std::printf("\nwrote %s (%.0f s of CPU)\n", csv_path.c_str(), total);
  return 0;
}
