// The front of run time against rest quality (README, "Rest, and how nu_c is
// found"): whole sweeps relaxed each way, on the presets' own scenes and several
// radii seeds, one thread.
//
//   bench_rest [--csv PATH] [--scene NAME]... [--seeds N] [--fine] [--max-relax K]
//
// Methods: the seed's literal protocol (dashpot MD, kinetic threshold alone), and
// certified rest (rest.hpp) reached by the dashpot MD alone, by FIRE from every
// compression, and by the dashpot MD then FIRE, each at force tolerances 1e-2,
// 1e-3 and 1e-4. Per sweep: wall time, MD steps, and the quality of its states:
//   fb_*        force_balance_max over states with a backbone (median, worst)
//   mismatch_*  wall_pressure_mismatch over loaded states, P > 1e-4 (median, worst)
//   z_c, excess_onset, nu_c_onset: the isostatic onset rule (nu_c.hpp) applied to
//               every state, at rest or not, so the literal protocol is judged too
//   z_c_old, nu_c_old: the former rule (first state with Z_rf >= 3)
//   transients  times rigidity (isostatic_excess >= 0) was lost after being had
//   hypostatic  states with Z_rf >= 3 whose backbone lacks contacts (excess < 0)
// --fine runs the teaching scene from 0.80 to 0.88 in steps of 0.0025 instead
// (literal and the default only): the sweep that showed the problem.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"

namespace {

using namespace granular;

struct Method {
  std::string name;
  std::vector<std::string> overrides;
  double tolerance = NAN;
};

struct Result {
  double seconds = 0;
  long long steps = 0;
  int states = 0, at_rest = 0, transients = 0, hypostatic = 0;
  double fb_median = NAN, fb_max = NAN, mismatch_median = NAN, mismatch_max = NAN;
  double z_c = NAN, excess_onset = NAN, nu_c_onset = NAN, nu_c_pressure = NAN, z_c_old = NAN, nu_c_old = NAN;
  std::string status = "ok";
};

double pressure(const Measurement& m, bool periodic) { return row_pressure(m, periodic); }

Result run(const Settings& s) {
  Result r;
  const bool periodic = s.box.boundary == Boundary::Periodic;
  std::vector<Measurement> rows;
  const auto t0 = std::chrono::steady_clock::now();
  long long steps = 0;
  try {
    Experiment e(s);
    while (!e.done()) e.advance(1 << 16);
    rows = e.rows();
    steps = e.world().steps();
  } catch (const Error& err) {
    r.status = err.kind() == ErrorKind::Relaxation ? "not-converged" : "error";
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = steps;
  r.states = static_cast<int>(rows.size());
  if (rows.empty()) return r;
  std::vector<double> fb, mm;
  bool rigid = false;
  for (const Measurement& m : rows) {
    r.at_rest += m.at_rest == 1;
    if (std::isfinite(m.isostatic_excess)) fb.push_back(m.force_balance_max);
    if (std::isfinite(m.wall_pressure_mismatch) && pressure(m, periodic) > 1e-4) mm.push_back(m.wall_pressure_mismatch);
    const bool now = rigid_backbone(m);
    r.transients += rigid && !now;
    rigid = now;
    r.hypostatic += m.z_rattler_free >= 3.0 - 1e-9 && !now;
  }
  if (!fb.empty()) r.fb_median = bench::median(fb), r.fb_max = *std::max_element(fb.begin(), fb.end());
  if (!mm.empty()) r.mismatch_median = bench::median(mm), r.mismatch_max = *std::max_element(mm.begin(), mm.end());
  // The onset rule on every state (as if each were at rest).
  std::vector<Measurement> all = rows;
  for (Measurement& m : all) m.at_rest = 1;
  NuCOptions opt;
  opt.periodic = periodic;
  const NuCEstimate est = estimate_nu_c(all, opt);
  if (est.z_found) r.z_c = est.z_c, r.excess_onset = est.excess_at_onset, r.nu_c_onset = est.z_nu_c;
  if (est.p_found) r.nu_c_pressure = est.p_nu_c;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].z_rattler_free >= 3.0 - 1e-9) {
      r.z_c_old = rows[i].z_rattler_free;
      r.nu_c_old = i > 0 ? 0.5 * (rows[i].nu + rows[i - 1].nu) : rows[i].nu;
      break;
    }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "bench_rest.csv";
  std::vector<std::string> scenes;
  int seeds = 4;
  bool fine = false;
  long long max_relax = 200000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--scene") && i + 1 < argc) scenes.push_back(argv[++i]);
    else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc) seeds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--fine")) fine = true;
    else if (!std::strcmp(argv[i], "--max-relax") && i + 1 < argc) max_relax = std::atoll(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_rest [--csv PATH] [--scene NAME]... [--seeds N] [--fine] [--max-relax K]\n");
      return 1;
    }
  }
  if (scenes.empty()) scenes = fine ? std::vector<std::string>{"teaching"}
                                    : std::vector<std::string>{"seed", "seed-gamma2", "periodic", "teaching"};
  std::vector<Method> methods = {{"seed-literal", {"protocol.relaxation=dashpot", "protocol.rest=kinetic"}}};
  if (fine) {
    methods.push_back({"default", {}});
  } else {
    for (const char* how : {"dashpot", "fire", "dashpot-fire"})
      for (double tol : {1e-2, 1e-3, 1e-4}) {
        char t[32];
        std::snprintf(t, sizeof t, "%g", tol);
        methods.push_back({how,
                           {std::string("protocol.relaxation=") + how, std::string("protocol.force_tolerance=") + t,
                            "protocol.max_relax_steps=" + std::to_string(max_relax)},
                           tol});
      }
  }
  std::FILE* out = std::fopen(csv.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "bench_rest: cannot write %s\n", csv.c_str());
    return 4;
  }
  std::printf("machine: %s\n", bench::machine().c_str());
  std::fprintf(out, "scene,seed,method,tolerance,seconds,steps,states,at_rest,status,fb_median,fb_max,"
                    "mismatch_median,mismatch_max,z_c,excess_onset,nu_c_onset,nu_c_pressure,z_c_old,nu_c_old,"
                    "transients,hypostatic\n");
  for (const std::string& scene : scenes)
    for (int seed = 1; seed <= seeds; ++seed)
      for (const Method& m : methods) {
        std::vector<std::string> o = m.overrides;
        o.push_back("grains.radii.seed=" + std::to_string(seed));
        if (fine) o.insert(o.end(), {"protocol.nu_start=0.80", "protocol.nu_end=0.88", "protocol.step=0.0025"});
        const Result r = run(load_preset(scene, o));
        std::fprintf(out, "%s,%d,%s,%g,%.4f,%lld,%d,%d,%s,%.4g,%.4g,%.4g,%.4g,%.4f,%.0f,%.5f,%.5f,%.4f,%.5f,%d,%d\n",
                     scene.c_str(), seed, m.name.c_str(), m.tolerance, r.seconds, r.steps, r.states, r.at_rest,
                     r.status.c_str(), r.fb_median, r.fb_max, r.mismatch_median, r.mismatch_max, r.z_c,
                     r.excess_onset, r.nu_c_onset, r.nu_c_pressure, r.z_c_old, r.nu_c_old, r.transients,
                     r.hypostatic);
        std::fflush(out);
        std::printf("%-12s seed %d %-13s tol %-6g %7.2f s  %2d states (%2d at rest) %-13s fb %.2g mismatch %.2g  "
                    "Z_c %.3f (excess %.0f) nu_c %.4f / %.4f, old rule %.4f; transients %d, hypostatic %d\n",
                    scene.c_str(), seed, m.name.c_str(), m.tolerance, r.seconds, r.states, r.at_rest,
                    r.status.c_str(), r.fb_max, r.mismatch_max, r.z_c, r.excess_onset, r.nu_c_onset,
                    r.nu_c_pressure, r.nu_c_old, r.transients, r.hypostatic);
        std::fflush(stdout);
      }
  std::fclose(out);
  return 0;
}
