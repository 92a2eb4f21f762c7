// Throughput of the MD step on a dense packing (granular::dense_packing, nu = 0.85,
// just above jamming) for N = 10^3 ... 10^6, on one thread and on more: particle-
// steps per second, the time of each phase of the step, and memory per particle.
//
//   bench_throughput [--csv PATH] [--sizes 1000,10000,...] [--threads 1,2]
//                    [--work PARTICLE_STEPS] [--repeats R] [--skin S] [--no-ledger]
//
// Each measurement runs about --work particle-steps (default 2e8) after a short
// warm-up, from the same start, R times; the median is reported. The grains get
// small random velocities (|v| ~ 0.02) so that contacts open and close and the
// neighbour list is rebuilt at a realistic rate, as during a relaxation.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "bench_common.hpp"
#include "granular/dense_packing.hpp"

namespace {

std::vector<long long> parse_list(const char* text) {
  std::vector<long long> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::atoll(item.c_str()));
  return out;
}

double resident_bytes() {
  long pages = 0, resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "bench_throughput.csv";
  std::vector<long long> sizes{1000, 10000, 100000, 1000000}, threads{1, 2};
  double work = 2e8;
  int repeats = 3;
  double skin = -1;      // the scene's (0.3) unless given
  bool ledger = true;    // --no-ledger: no energy sums, as LAMMPS's gran/hooke
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) sizes = parse_list(argv[++i]);
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = parse_list(argv[++i]);
    else if (!std::strcmp(argv[i], "--work") && i + 1 < argc) work = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--skin") && i + 1 < argc) skin = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-ledger")) ledger = false;
    else {
      std::fprintf(stderr, "usage: bench_throughput [--csv PATH] [--sizes N,N,...] [--threads T,T,...] "
                           "[--work PARTICLE_STEPS] [--repeats R] [--skin S] [--no-ledger]\n");
      return 1;
    }
  }
  std::FILE* out = std::fopen(csv.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "bench_throughput: cannot write %s\n", csv.c_str());
    return 4;
  }
  std::printf("machine: %s\n", granular::bench::machine().c_str());
  std::fprintf(out, "particles,threads,steps,repeats,median_seconds,particle_steps_per_second,"
                    "ns_per_particle_step,integrate,neighbours,forces,walls,observables,neighbour_builds,"
                    "listed_pairs_per_particle,bytes_per_particle\n");
  for (long long n_target : sizes) {
    for (long long t : threads) {
      const double rss0 = resident_bytes();
      granular::DensePacking d = granular::dense_packing(static_cast<int>(n_target));
      std::mt19937_64 gen(42);
      std::normal_distribution<double> kick(0.0, 0.014);  // |v| ~ 0.02 in 2D
      for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = kick(gen), d.state.vy[i] = kick(gen);
      granular::WorldSettings ws = d.world;
      ws.threads = static_cast<int>(t);
      if (skin > 0) ws.skin = skin;
      ws.ledger = ledger;
      const int n = d.state.size();
      const long long steps = std::max<long long>(20, static_cast<long long>(work / n));
      std::vector<double> seconds;
      granular::StepProfile profile;
      long long builds = 0;
      double bytes = 0, pairs = 0;
      for (int r = 0; r < repeats; ++r) {
        granular::World w(d.state, d.box, ws);
        for (int k = 0; k < 10; ++k) w.step();
        if (r == 0) bytes = (resident_bytes() - rss0) / n;
        w.reset_profile();
        const long long b0 = w.neighbours().builds();
        const auto t0 = std::chrono::steady_clock::now();
        for (long long k = 0; k < steps; ++k) w.step();
        seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        profile = w.profile();
        builds = w.neighbours().builds() - b0;
        pairs = static_cast<double>(w.neighbours().pair_count()) / n;
      }
      const double med = granular::bench::median(seconds);
      const double rate = static_cast<double>(n) * static_cast<double>(steps) / med;
      const double total = profile.total() > 0 ? profile.total() : 1.0;
      std::printf("N = %8d  threads %lld  %.3g particle-steps/s  (%.1f ns each; forces %.0f%%, neighbours %.0f%%, "
                  "integrate %.0f%%, observables %.0f%%; %.2f listed pairs/particle, %lld rebuilds in %lld steps; %.0f bytes/particle)\n",
                  n, t, rate, 1e9 / rate, 100 * profile.forces / total, 100 * profile.neighbours / total,
                  100 * profile.integrate / total, 100 * profile.observables / total, pairs, builds, steps, bytes);
      std::fflush(stdout);
      std::fprintf(out, "%d,%lld,%lld,%d,%.6g,%.6g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%lld,%.3f,%.1f\n", n, t, steps,
                   repeats, med, rate, 1e9 / rate, profile.integrate / total, profile.neighbours / total,
                   profile.forces / total, profile.walls / total, profile.observables / total, builds, pairs, bytes);
    }
  }
  std::fclose(out);
  return 0;
}
