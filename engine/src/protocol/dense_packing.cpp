#include "dense_packing.hpp"

#include <cmath>

#include "granular/experiment.hpp"
#include "granular/presets.hpp"
#include "spatial_order.hpp"

namespace granular {
namespace {

struct Base {
  State state;
  Box box;
  WorldSettings world;
};

const Base& base() {
  static const Base b = [] {
    Experiment e(load_preset("periodic", {"protocol.nu_end=0.85"}));
    while (!e.done()) e.advance(1 << 20);
    return Base{e.world().state(), e.world().box(), e.world().settings()};
  }();
  return b;
}

}  // namespace

DensePacking dense_packing(int min_grains) {
  const Base& b = base();
  const int n0 = b.state.n_free;
  const int tiles = std::max(1, (min_grains + n0 - 1) / n0);
  const int kx = std::max(1, static_cast<int>(std::lround(std::sqrt(tiles * b.box.height / b.box.width))));
  const int ky = (tiles + kx - 1) / kx;
  DensePacking d;
  d.tiles_x = kx;
  d.tiles_y = ky;
  d.base_grains = n0;
  d.world = b.world;
  d.box = b.box;
  d.box.width = b.box.width * kx;
  d.box.height = b.box.height * ky;
  State& s = d.state;
  s.resize(n0 * kx * ky);
  s.n_free = s.size();
  int k = 0;
  for (int ty = 0; ty < ky; ++ty)
    for (int tx = 0; tx < kx; ++tx)
      for (int i = 0; i < n0; ++i, ++k) {
        s.x[k] = b.state.x[i] + tx * b.box.width;
        s.y[k] = b.state.y[i] + ty * b.box.height;
        s.vx[k] = b.state.vx[i];
        s.vy[k] = b.state.vy[i];
        s.fx[k] = b.state.fx[i];
        s.fy[k] = b.state.fy[i];
        s.radius[k] = b.state.radius[i];
        s.mass[k] = b.state.mass[i];
        s.inv_mass[k] = b.state.inv_mass[i];
      }
  sort_spatially(s, d.box);
  return d;
}

}  // namespace granular
