// Packings the mechanics tests share: a compressed triangular crystal (closed
// forms), and small polydisperse packings at rest above their jamming point.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/fire.hpp"
#include "granular/jamming.hpp"
#include "granular/presets.hpp"
#include "granular/relaxation.hpp"
#include "granular/world.hpp"

namespace granular::test {

// nx x ny equal disks of radius `radius` on a triangular lattice of spacing a
// (ny even) in a periodic box that fits it exactly; unit masses, no dashpot.
inline World triangular_crystal(int nx, int ny, double a, double radius = 0.5) {
  State s;
  s.resize(nx * ny);
  s.n_free = nx * ny;
  const double row = a * std::sqrt(3.0) / 2.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int k = j * nx + i;
      s.x[k] = (i + 0.5 * (j % 2) + 0.25) * a;
      s.y[k] = (j + 0.5) * row;
      s.radius[k] = radius;
      s.mass[k] = 1.0;
      s.inv_mass[k] = 1.0;
    }
  Box box;
  box.periodic_y = true;
  box.width = nx * a;
  box.height = ny * row;
  WorldSettings ws;
  ws.law.k_n = 1.0;
  ws.law.gamma_n = 0.0;
  ws.dt = 0.02;
  return World(s, box, ws);
}

// The scene `preset` with `grains` grains (the width scaled to keep its
// aspect), relaxed by FIRE to rest at nu, certified at force_tolerance.
inline std::unique_ptr<Experiment> experiment_at(const std::string& preset, int grains, double nu,
                                                 double force_tolerance, std::vector<std::string> extra = {}) {
  Settings base = load_preset(preset);
  const double width = base.box.width * std::sqrt(static_cast<double>(grains) / base.grains.count);
  std::vector<std::string> sets = {fmt::format("grains.count={}", grains),
                                   fmt::format("box.width={:.17g}", width),
                                   fmt::format("protocol.nu_start={:.17g}", nu),
                                   fmt::format("protocol.nu_end={:.17g}", nu),
                                   "protocol.relaxation=\"fire\"",
                                   "protocol.relaxation_threshold=1e-14",
                                   fmt::format("protocol.force_tolerance={:g}", force_tolerance)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  auto e = std::make_unique<Experiment>(load_preset(preset, sets));
  while (!e->done()) e->advance(1 << 14);
  return e;
}

inline World packing_at(const std::string& preset, int grains, double nu, double force_tolerance,
                        std::vector<std::string> extra = {}) {
  return experiment_at(preset, grains, nu, force_tolerance, std::move(extra))->world();
}

// At rest nu_J + dnu above the jamming point of the packing `preset` makes at
// 0.80 (the finder's search, then an affine compression and FIRE), certified at
// force_tolerance, with one inertia for all grains.
inline World above_jamming(const std::string& preset, int grains, double dnu, double force_tolerance = 1e-11,
                           std::vector<std::string> extra = {}) {
  const auto e = experiment_at(preset, grains, 0.80, 1e-3, std::move(extra));
  JamOptions jo;
  jo.nu_low = 0.80;
  jo.nu_high = 0.92;
  jo.tolerance = 1e-4;
  JammingFinder finder(e->settings(), e->stability(), e->world(), jo);
  while (!finder.advance(1 << 16)) {
  }
  UniformInertia m = with_uniform_inertia(finder.jammed_state());
  const State& s = m.world.state();
  const double free_area = std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
  compress_affinely_to(m.world, finder.nu_j() + dnu, free_area);
  ProtocolSettings p = e->settings().protocol;
  p.relaxation = Relaxation::Fire;
  p.force_tolerance = force_tolerance;
  p.relaxation_threshold = 1e-16;
  Relaxer r(p, m.stability, m.world.settings());
  relax_until_rest(m.world, r, p, "above_jamming");
  return m.world;
}

}  // namespace granular::test
