// Throughput of the presets' own sweeps: particle-steps per second of the MD as
// the protocol runs it (relaxation and compression included), one thread.
//
//   bench_presets [--csv PATH] [--repeats R] [--steps S] [--preset NAME]...
//
// Each preset's experiment is built, advanced past its approach phase by a warm-up
// of S steps, then timed over S more steps, R times from the same start; the
// median is reported with the phase profile of the last repetition.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/presets.hpp"
#include "bench_common.hpp"
#include "neighbour_list.hpp"

int main(int argc, char** argv) {
  std::string csv = "bench_presets.csv";
  int repeats = 5;
  long long steps = 20000;
  std::vector<std::string> presets;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) steps = std::atoll(argv[++i]);
    else if (!std::strcmp(argv[i], "--preset") && i + 1 < argc) presets.push_back(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_presets [--csv PATH] [--repeats R] [--steps S] [--preset NAME]...\n");
      return 1;
    }
  }
  if (presets.empty()) presets = {"seed", "seed-gamma2", "periodic", "teaching", "large"};
  std::FILE* out = std::fopen(csv.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "bench_presets: cannot write %s\n", csv.c_str());
    return 4;
  }
  std::printf("machine: %s\n", granular::bench::machine().c_str());
  std::fprintf(out, "preset,particles,steps,repeats,median_seconds,particle_steps_per_second,"
                    "integrate,neighbours,forces,walls,observables,neighbour_builds\n");
  for (const std::string& name : presets) {
    granular::Experiment warm(granular::load_preset(name));
    warm.advance(steps);  // past the placement, into the approach
    std::vector<double> seconds;
    granular::StepProfile profile;
    long long builds = 0;
    for (int r = 0; r < repeats; ++r) {
      granular::Experiment e = granular::Experiment(granular::load_preset(name));
      e.advance(steps);
      e.world().reset_profile();
      const long long b0 = e.world().neighbours().builds();
      const auto t0 = std::chrono::steady_clock::now();
      e.advance(steps);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      profile = e.world().profile();
      builds = e.world().neighbours().builds() - b0;
    }
    const int n = warm.world().state().size();
    const double med = granular::bench::median(seconds);
    const double rate = static_cast<double>(n) * static_cast<double>(steps) / med;
    const double total = profile.total() > 0 ? profile.total() : 1.0;
    std::printf("%-12s %7d particles  %.3g particle-steps/s  (forces %.0f%%, neighbours %.0f%%, integrate %.0f%%)\n",
                name.c_str(), n, rate, 100 * profile.forces / total, 100 * profile.neighbours / total,
                100 * profile.integrate / total);
    std::fprintf(out, "%s,%d,%lld,%d,%.6g,%.6g,%.4g,%.4g,%.4g,%.4g,%.4g,%lld\n", name.c_str(), n, steps, repeats, med,
                 rate, profile.integrate / total, profile.neighbours / total, profile.forces / total,
                 profile.walls / total, profile.observables / total, builds);
  }
  std::fclose(out);
  return 0;
}
