// bench_moduli: the mechanics' run times (moduli.hpp, spectrum.hpp) on periodic
// and walled packings at rest a little above jamming (nu = 0.86 and 0.85), at
// 1000 to 10^4 grains: the Hessian's assembly, the moduli with each solver (and
// their ratio in the same run), the lowest 20 modes, and the whole spectrum up
// to 2000 grains. Medians of --repeat runs.
//
//   bench_moduli [--sizes 1000,2000,10000] [--repeat 5] [--csv FILE]
//
// Targets (#24 item 7): moduli of 2000 grains <= 0.2 s, of 10^4 <= 2 s; the
// lowest 20 modes of 10^4 <= 5 s; the full spectrum of 1000 <= 2 s.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/moduli.hpp"
#include "granular/presets.hpp"
#include "granular/spectrum.hpp"
#include "bench_common.hpp"
#include "hessian.hpp"

using namespace granular;

namespace {

World packing(const std::string& preset, int grains, double nu) {
  const Settings base = load_preset(preset);
  const double width = base.box.width * std::sqrt(static_cast<double>(grains) / base.grains.count);
  Experiment e(load_preset(preset, {fmt::format("grains.count={}", grains), fmt::format("box.width={:.17g}", width),
                                    fmt::format("protocol.nu_start={}", nu), fmt::format("protocol.nu_end={}", nu),
                                    "protocol.relaxation=\"fire\"", "protocol.force_tolerance=1e-6"}));
  while (!e.done()) e.advance(1 << 16);
  return e.world();
}

double seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {1000, 2000, 10000};
  int repeat = 5;
  std::string csv = "bench_moduli.csv";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--sizes")) {
      sizes.clear();
      for (char* t = std::strtok(argv[i + 1], ","); t; t = std::strtok(nullptr, ",")) sizes.push_back(std::atoi(t));
    } else if (!std::strcmp(argv[i], "--repeat")) {
      repeat = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--csv")) {
      csv = argv[i + 1];
    }
  }
  std::ofstream out(csv);
  out << "# " << bench::machine() << "\n";
  out << "scene,grains,backbone,task,median_s,min_s,repeats\n";
  std::printf("machine: %s\n", bench::machine().c_str());
  for (const char* preset : {"periodic", "seed"}) {
    for (int n : sizes) {
      const World w = packing(preset, n, std::string(preset) == "periodic" ? 0.86 : 0.85);
      const std::vector<Contact> contacts = w.contacts();
      const Rattlers r = find_rattlers(w.state(), contacts);
      Hessian h;
      auto row = [&](const std::string& task, const std::function<void()>& f, int times) {
        std::vector<double> t;
        for (int k = 0; k < times; ++k) t.push_back(seconds(f));
        const double med = bench::median(t), lo = *std::min_element(t.begin(), t.end());
        out << fmt::format("{},{},{},{},{:.6g},{:.6g},{}\n", preset, n, h.grains.size(), task, med, lo, times);
        std::printf("%-9s %6d grains (%6zu backbone)  %-22s median %8.4f s\n", preset, n, h.grains.size(), task.c_str(), med);
        std::fflush(stdout);
        return med;
      };
      row("hessian", [&] { h = build_hessian(w.state(), contacts, r, 1.0); }, repeat);
      row("moduli", [&] { elastic_moduli(w); }, repeat);  // contacts, rattlers, Hessian and solve
      const double simplicial = row("moduli_solve_simplicial", [&] { elastic_moduli(w.state(), w.box(), h, ModuliSolver::Simplicial); }, repeat);
      if (cholmod_available()) {
        const double chol = row("moduli_solve_cholmod", [&] { elastic_moduli(w.state(), w.box(), h, ModuliSolver::Cholmod); }, repeat);
        out << fmt::format("{},{},{},cholmod_over_simplicial,{:.4g},,\n", preset, n, h.grains.size(), chol / simplicial);
      }
      row("lowest_20_modes", [&] { lowest_modes(w.state(), w.box(), h, 20); }, std::min(repeat, 3));
      if (n <= 2000) row("full_spectrum", [&] { full_spectrum(w.state(), w.box(), h); }, std::min(repeat, 3));
    }
  }
  std::printf("CSV: %s\n", csv.c_str());
  return 0;
}
