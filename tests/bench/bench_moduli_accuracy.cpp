// bench_moduli_accuracy: the polish (mechanics.hpp) as run time against error.
// States of the periodic scene nu_J + dnu above its jamming point, certified at
// the sweeps' force balance (1e-3), are relaxed on to each tolerance and
// measured; the error is against the same state relaxed to 1e-10, whose moduli
// are also measured by finite strain (finite_strain.hpp, strain 1e-3 dnu).
//
//   bench_moduli_accuracy [--csv FILE]
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "granular/experiment.hpp"
#include "granular/jamming.hpp"
#include "granular/mechanics.hpp"
#include "granular/presets.hpp"
#include "bench_common.hpp"
#include "finite_strain.hpp"

using namespace granular;

int main(int argc, char** argv) {
  std::string csv = "bench_moduli_accuracy.csv";
  for (int i = 1; i + 1 < argc; i += 2)
    if (!std::strcmp(argv[i], "--csv")) csv = argv[i + 1];
  const Settings settings = load_preset("periodic");
  JamOptions jo;
  jo.nu_low = settings.protocol.nu_start;
  jo.nu_high = settings.protocol.nu_end;
  jo.step = settings.protocol.step;
  Settings start = settings;
  start.protocol.nu_start = start.protocol.nu_end = jo.nu_low;
  Experiment e(start);
  while (!e.done()) e.advance(1 << 14);
  JammingFinder finder(settings, e.stability(), e.world(), jo);
  while (!finder.advance(1 << 14)) {
  }
  std::ofstream out(csv);
  out << "# " << bench::machine() << "\n";
  out << "dnu,tolerance,polish_steps,seconds,B,G_simple,G_pure,lowest_eigenvalue,err_B,err_G_simple,err_G_pure,"
         "fs_B,fs_G_simple,fs_G_pure\n";
  std::printf("machine: %s\nnu_J = %.6f\n", bench::machine().c_str(), finder.nu_j());
  CompressionAboveJamming above(finder.jammed_state(), finder.nu_j(), settings.protocol);
  for (double dnu : {1e-4, 1e-3, 1e-2}) {
    above.advance_to(dnu, {}, "bench");
    const World model = with_model_inertia(above.world(), finder.jammed_state());
    MechanicsOptions ref_o;
    ref_o.rest_tolerance = 1e-10;
    const Mechanics ref = measure_mechanics(model, ref_o);
    // The reference state itself, for finite strain.
    FiniteStrainOptions fo;
    fo.strain = 1e-3 * dnu;
    fo.force_tolerance = 1e-10;
    ProtocolSettings p = fire_to_force_balance(1e-10, 2'000'000);
    UniformInertia u = with_uniform_inertia(model);
    Relaxer r(p, u.stability, u.world.settings());
    relax_until_rest(u.world, r, p, "bench reference");
    const FiniteStrainModuli fs = finite_strain_moduli(u.world, fo);
    for (double tol : {0.0, 1e-5, 1e-7, 1e-9}) {
      MechanicsOptions o;
      o.rest_tolerance = tol;
      const auto t0 = std::chrono::steady_clock::now();
      const Mechanics m = measure_mechanics(model, o);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      auto err = [](double a, double b) { return std::fabs(a - b) / std::fabs(b); };
      const ElasticModuli& a = m.moduli;
      const ElasticModuli& b = ref.moduli;
      out << fmt::format("{},{},{},{:.4g},{:.8g},{:.8g},{:.8g},{:.6g},{:.3g},{:.3g},{:.3g},{:.8g},{:.8g},{:.8g}\n", dnu,
                         tol, m.polish_steps, s, a.bulk, a.shear_simple, a.shear_pure, m.lowest_eigenvalue,
                         err(a.bulk, b.bulk), err(a.shear_simple, b.shear_simple), err(a.shear_pure, b.shear_pure),
                         fs.bulk, fs.shear_simple, fs.shear_pure);
      std::printf("dnu %-6g tol %-6g steps %6lld %7.4f s  B %.6g  G_pure %.6g  err B %.2g G_pure %.2g\n", dnu, tol,
                  m.polish_steps, s, a.bulk, a.shear_pure, err(a.bulk, b.bulk), err(a.shear_pure, b.shear_pure));
    }
    std::printf("   reference B %.8g G_simple %.8g G_pure %.8g; finite strain %.8g %.8g %.8g\n", ref.moduli.bulk,
                ref.moduli.shear_simple, ref.moduli.shear_pure, fs.bulk, fs.shear_simple, fs.shear_pure);
    std::fflush(stdout);
  }
  std::printf("CSV: %s\n", csv.c_str());
  return 0;
}
