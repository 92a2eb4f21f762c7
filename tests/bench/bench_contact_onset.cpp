// What time.contact_onset = "crossing" costs (contact_onset.hpp): seconds per
// step with "step" and "crossing", one engine thread, on
//  dense  the dense packing (granular::dense_packing, nu = 0.85) with small random
//         velocities (|v| ~ 0.02), where most contacts persist from step to step;
//  gas    a dilute periodic gas (nu = 0.3, |v| ~ 0.1), where contacts begin and
//         end all the time;
// for the half-step and corrected schemes, gamma_n = 1, dt = t_col / 50 of the
// smallest pair. Columns: the time per step (median of --repeats rounds, the
// onsets alternating), the crossings corrected per step and per grain, and the
// ratio crossing / step.
//
//   bench_contact_onset [--csv PATH] [--grains N] [--steps S] [--repeats R]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "granular/world.hpp"
#include "bench_common.hpp"
#include "dense_packing.hpp"
#include "dilute_gas.hpp"

namespace {

using namespace granular;
using Clock = std::chrono::steady_clock;

struct Scene {
  const char* name;
  State state;
  Box box;
};

Scene dense(int grains) {
  DensePacking d = dense_packing(grains);
  std::mt19937_64 gen(5);
  std::normal_distribution<double> kick(0.0, 0.02);
  for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = kick(gen), d.state.vy[i] = kick(gen);
  return {"dense", d.state, d.box};
}

Scene gas(int grains) {
  DiluteGas g = dilute_gas(grains);
  return {"gas", g.state, g.box};
}

struct Timing {
  double seconds_per_step = 0.0;
  double crossings_per_step = 0.0;
};

Timing run(const Scene& sc, DampingVelocity d, ContactOnset onset, long long steps, bool count) {
  WorldSettings ws;
  ws.law = ContactLaw{1.0, 1.0, false};
  ws.dt = 0.02 * smallest_pair_collision_time(sc.state, ws.law);
  ws.damping = d;
  ws.contact_onset = onset;
  World w(sc.state, sc.box, ws);
  for (int k = 0; k < 200; ++k) w.step();  // warm-up: the kernel choice, the list
  Timing t;
  const auto t0 = Clock::now();
  for (long long k = 0; k < steps; ++k) w.step();
  t.seconds_per_step = std::chrono::duration<double>(Clock::now() - t0).count() / steps;
  if (count) {
    // Crossings, counted apart from the timing: contacts whose touching state
    // changed between two steps' force passes.
    World c(sc.state, sc.box, ws);
    long long changes = 0;
    auto touching = [&] {
      std::vector<long long> keys;
      for (const Contact& k : c.contacts()) keys.push_back(static_cast<long long>(k.i) * c.state().size() + k.j);
      std::sort(keys.begin(), keys.end());
      return keys;
    };
    std::vector<long long> before = touching();
    const long long sample = std::min<long long>(steps, 2000);
    for (long long k = 0; k < sample; ++k) {
      c.step();
      std::vector<long long> now = touching(), diff;
      std::set_symmetric_difference(before.begin(), before.end(), now.begin(), now.end(), std::back_inserter(diff));
      changes += static_cast<long long>(diff.size());
      before.swap(now);
    }
    t.crossings_per_step = static_cast<double>(changes) / sample;
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path = "bench_contact_onset.csv";
  int grains = 4000, repeats = 5;
  long long steps = 4000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv_path = argv[++i];
    else if (!std::strcmp(argv[i], "--grains") && i + 1 < argc) grains = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) steps = std::atoll(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bench_contact_onset [--csv PATH] [--grains N] [--steps S] [--repeats R]\n");
      return 1;
    }
  }
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "bench_contact_onset: cannot write %s\n", csv_path.c_str());
    return 1;
  }
  const std::string machine = bench::machine();
  std::printf("machine: %s\n", machine.c_str());
  std::fprintf(csv, "# bench_contact_onset; machine: %s; one engine thread\n", machine.c_str());
  std::fprintf(csv, "scene,grains,scheme,step_s_per_step,crossing_s_per_step,ratio,crossings_per_step,"
                    "crossings_per_grain_step\n");
  std::printf("%-6s %6s %-10s %14s %14s %7s %12s %14s\n", "scene", "grains", "scheme", "step s/step", "crossing s/step",
              "ratio", "crossings", "per grain");
  for (const Scene& sc : {dense(grains), gas(grains)}) {
    for (DampingVelocity d : {DampingVelocity::HalfStep, DampingVelocity::Corrected}) {
      std::vector<double> a, b;
      double crossings = 0.0;
      for (int r = 0; r < repeats; ++r) {
        a.push_back(run(sc, d, ContactOnset::Step, steps, false).seconds_per_step);
        const Timing t = run(sc, d, ContactOnset::Crossing, steps, r == 0);
        b.push_back(t.seconds_per_step);
        if (r == 0) crossings = t.crossings_per_step;
      }
      const double ta = bench::median(a), tb = bench::median(b);
      const int n = sc.state.n_free;
      std::fprintf(csv, "%s,%d,%s,%.6g,%.6g,%.4f,%.4g,%.4g\n", sc.name, n, to_string(d), ta, tb, tb / ta, crossings,
                   crossings / n);
      std::printf("%-6s %6d %-10s %14.4g %14.4g %7.3f %12.4g %14.4g\n", sc.name, n, to_string(d), ta, tb, tb / ta,
                  crossings, crossings / n);
      std::fflush(stdout);
    }
  }
  std::fclose(csv);
  return 0;
}
