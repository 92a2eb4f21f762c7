// The speed of certified work (README, "Rest, and how nu_c is found"), one
// thread, medians of R repeats taken round by round, each task from scratch:
//   teaching_certified   the teaching preset's sweep as it ships (FIRE to certified
//                        rest, nu 0.78 -> 0.88, step 0.01)
//   teaching_seed_literal the same sweep relaxed the seed's way (dashpot MD to the
//                        kinetic threshold alone): the baseline, same process
//   teaching_jam         `granular jam teaching` to dnu = 1e-4: the packing at rest
//                        at nu_start, then the finder
//   teaching_jam_scene_masses  the same with FIRE on the scene's masses
//                        (JamOptions::uniform_inertia = false): the baseline
//   teaching_jam_two_threads   teaching_jam with the next trial run ahead on a
//                        second thread (JamOptions::threads = 2, the command's
//                        default on 2 cores): the same trials, wall time
//   seed_certified, seed_jam   the same for the seed's scene
//
//   bench_certified [--csv PATH] [--repeats R] [--task NAME]...
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "granular/experiment.hpp"
#include "granular/jamming.hpp"
#include "granular/presets.hpp"

namespace {

using namespace granular;

struct Outcome {
  long long steps = 0;
  double value = 0;  // nu_c of the sweep's estimate, or nu_J
};

Outcome sweep(const std::string& preset, const std::vector<std::string>& o) {
  Experiment e(load_preset(preset, o));
  while (!e.done()) e.advance(1 << 16);
  return {e.world().steps(), e.rows().empty() ? 0.0 : e.rows().back().nu};
}

Outcome jam(const std::string& preset, bool uniform_inertia = true, int threads = 1) {
  Settings s = load_preset(preset);
  JamOptions opt;
  opt.uniform_inertia = uniform_inertia;
  opt.threads = threads;
  const bench::JamRun r = bench::jam_as_the_command_does(s, opt);
  return {r.steps, r.nu_j};
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "bench_certified.csv";
  int repeats = 3;
  std::vector<std::string> only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--task") && i + 1 < argc) only.push_back(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_certified [--csv PATH] [--repeats R] [--task NAME]...\n");
      return 1;
    }
  }
  const std::vector<std::pair<std::string, std::function<Outcome()>>> tasks = {
      {"seed_certified", [] { return sweep("seed", {}); }},
      {"seed_jam", [] { return jam("seed"); }},
      {"teaching_certified", [] { return sweep("teaching", {}); }},
      {"teaching_seed_literal",
       [] { return sweep("teaching", {"protocol.relaxation=dashpot", "protocol.rest=kinetic"}); }},
      {"teaching_jam", [] { return jam("teaching"); }},
      {"teaching_jam_scene_masses", [] { return jam("teaching", false); }},
      {"teaching_jam_two_threads", [] { return jam("teaching", true, 2); }},
  };
  std::FILE* out = std::fopen(csv.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "bench_certified: cannot write %s\n", csv.c_str());
    return 4;
  }
  std::printf("machine: %s\n", bench::machine().c_str());
  std::fprintf(out, "task,repeats,median_seconds,min_seconds,steps,result\n");
  // Round by round, every task once a round: this VM's speed drifts between
  // minutes, and a slow spell then costs every task one repeat instead of one
  // task all of its repeats (the ratios above compare tasks).
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < tasks.size(); ++k)
    if (only.empty() || std::find(only.begin(), only.end(), tasks[k].first) != only.end()) chosen.push_back(k);
  std::vector<std::vector<double>> seconds(tasks.size());
  std::vector<Outcome> outcome(tasks.size());
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t k : chosen) {
      const auto t0 = std::chrono::steady_clock::now();
      outcome[k] = tasks[k].second();
      seconds[k].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  for (std::size_t k : chosen) {
    const std::string& name = tasks[k].first;
    const Outcome& o = outcome[k];
    const double med = bench::median(seconds[k]), lo = *std::min_element(seconds[k].begin(), seconds[k].end());
    std::fprintf(out, "%s,%d,%.4f,%.4f,%lld,%.6f\n", name.c_str(), repeats, med, lo, o.steps, o.value);
    std::printf("%-22s median %7.3f s (min %.3f) over %d, %lld steps, result %.6f\n", name.c_str(), med, lo, repeats,
                o.steps, o.value);
  }
  std::fclose(out);
  return 0;
}
