// Throughput of the MD step on a dense packing (granular::dense_packing, nu = 0.85,
// just above jamming) for N = 10^3 ... 10^6, on one thread and on more: particle-
// steps per second, the time of each phase of the step, and memory per particle.
//
//   bench_throughput [--csv PATH] [--sizes 1000,10000,...] [--threads 1,2]
//                    [--work PARTICLE_STEPS] [--repeats R] [--skin S] [--no-ledger]
//
// Each measurement runs about --work particle-steps (default 2e8) after a short
// warm-up, from the same start, R times, the R rounds going over every size and
// thread count in turn; the median is reported. The grains get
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
#include "dense_packing.hpp"
#include "neighbour_list.hpp"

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
  // The packings first, each with the memory it and its World take; then the
  // repeats round-robin over every size and thread count, so that a machine
  // whose speed drifts (a shared one) hits every size alike and the ratio
  // between sizes compares like with like.
  struct Size {
    granular::DensePacking d;
    long long steps = 0;
    double bytes = 0;
  };
  std::vector<Size> packings;
  for (long long n_target : sizes) {
    const double rss0 = resident_bytes();
    Size z{granular::dense_packing(static_cast<int>(n_target))};
    std::mt19937_64 gen(42);
    std::normal_distribution<double> kick(0.0, 0.014);  // |v| ~ 0.02 in 2D
    for (int i = 0; i < z.d.state.n_free; ++i) z.d.state.vx[i] = kick(gen), z.d.state.vy[i] = kick(gen);
    if (skin > 0) z.d.world.skin = skin;
    z.d.world.ledger = ledger;
    const int n = z.d.state.size();
    z.steps = std::max<long long>(20, static_cast<long long>(work / n));
    {
      granular::World w(z.d.state, z.d.box, z.d.world);
      for (int k = 0; k < 10; ++k) w.step();
      z.bytes = (resident_bytes() - rss0) / n;
    }
    packings.push_back(std::move(z));
  }
  struct Result {
    std::vector<double> seconds;
    granular::StepProfile profile;
    long long builds = 0;
    double pairs = 0;
  };
  std::vector<std::vector<Result>> results(packings.size(), std::vector<Result>(threads.size()));
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t p = 0; p < packings.size(); ++p) {
      for (std::size_t q = 0; q < threads.size(); ++q) {
        const Size& z = packings[p];
        granular::WorldSettings ws = z.d.world;
        ws.threads = static_cast<int>(threads[q]);
        granular::World w(z.d.state, z.d.box, ws);
        for (int k = 0; k < 10; ++k) w.step();
        w.reset_profile();
        const long long b0 = w.neighbours().builds();
        const auto t0 = std::chrono::steady_clock::now();
        for (long long k = 0; k < z.steps; ++k) w.step();
        Result& res = results[p][q];
        res.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        res.profile = w.profile();
        res.builds = w.neighbours().builds() - b0;
        res.pairs = static_cast<double>(w.neighbours().pair_count()) / z.d.state.size();
      }
    }
  }
  for (std::size_t p = 0; p < packings.size(); ++p) {
    for (std::size_t q = 0; q < threads.size(); ++q) {
      const Size& z = packings[p];
      const Result& res = results[p][q];
      const int n = z.d.state.size();
      const long long t = threads[q], steps = z.steps, builds = res.builds;
      const double pairs = res.pairs, bytes = z.bytes;
      const granular::StepProfile& profile = res.profile;
      const double med = granular::bench::median(res.seconds);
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
