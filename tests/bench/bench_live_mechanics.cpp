// bench_live_mechanics: what the GUI's Mechanics section costs the engine, per
// state at rest of the scenes as the GUI sweeps them (the scene's masses and
// tolerances, not the ensemble's uniform inertia): measure_mechanics with the
// GUI's K lowest modes and their vectors, split into the polish (FIRE on to a
// force balance of 1e-7) and the linear response and modes (the same call on
// the polished state, which needs no polish). This is what decided that the
// GUI measures on a worker thread and not between the engine's 5 ms slices
// (simulation_thread.hpp).
//
//   bench_live_mechanics [--scenes teaching,periodic] [--modes 8] [--csv FILE]
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "granular/experiment.hpp"
#include "granular/mechanics.hpp"
#include "granular/presets.hpp"

using namespace granular;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenes = {"teaching", "periodic"};
  int modes = 8;
  std::string csv = "bench_live_mechanics.csv";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--scenes")) {
      scenes.clear();
      for (char* t = std::strtok(argv[i + 1], ","); t; t = std::strtok(nullptr, ",")) scenes.emplace_back(t);
    } else if (!std::strcmp(argv[i], "--modes")) {
      modes = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--csv")) {
      csv = argv[i + 1];
    }
  }
  std::ofstream out(csv);
  out << "# " << bench::machine() << "\n";
  out << "scene,nu,grains,backbone,polish_steps,total_s,polish_s,response_and_modes_s,moduli_s,modes_s,note\n";
  std::printf("machine: %s\n", bench::machine().c_str());
  std::vector<double> totals;
  for (const std::string& scene : scenes) {
    Experiment e(load_preset(scene));
    MechanicsOptions o;
    o.modes = modes;
    while (!e.done())
      e.advance(1 << 14, [&](const Measurement& m, const World& w) {
        const auto t0 = std::chrono::steady_clock::now();
        Mechanics mech;
        std::string note;
        try {
          mech = measure_mechanics(w, o);
        } catch (const std::exception& x) {
          note = x.what();
        }
        const double total = seconds_since(t0);
        // The linear response and modes alone: the same call with no polish
        // (rest_tolerance 0 measures the state as it is; the cost is the same on
        // the polished one), so polish = total - response.
        double response = total;
        if (note.empty() && mech.polish_steps > 0) {
          MechanicsOptions as_is = o;
          as_is.rest_tolerance = 0;
          const auto t1 = std::chrono::steady_clock::now();
          try {
            (void)measure_mechanics(w, as_is);
          } catch (const std::exception&) {
          }
          response = seconds_since(t1);
        }
        totals.push_back(total);
        std::string n = note.empty() ? mech.note : note;
        for (char& c : n)
          if (c == ',') c = ';';
        out << fmt::format("{},{:.4f},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{}\n", scene, m.nu,
                           w.state().n_free, mech.moduli.backbone, mech.polish_steps, total,
                           total - response, response, mech.moduli.seconds, mech.modes.seconds, n);
        std::printf("%s nu %.4f backbone %d polish %lld steps: total %.3f s (polish ~%.3f, response+modes %.3f; "
                    "moduli %.3f, modes %.3f) %s\n",
                    scene.c_str(), m.nu, mech.moduli.backbone, mech.polish_steps, total, total - response, response,
                    mech.moduli.seconds, mech.modes.seconds, n.c_str());
        std::fflush(stdout);
      });
  }
  std::printf("median total %.3f s over %zu states; CSV in %s\n", bench::median(totals), totals.size(), csv.c_str());
  return 0;
}
