// A fixed, named dense scene for benchmarks and tests: the periodic preset swept
// quasi-statically to nu = 0.85 (just above jamming, Z ~ 4), then tiled
// kx x ky times into a larger periodic box. Tiling a periodic relaxed packing
// gives a relaxed packing of any size in milliseconds, with every tile's grains
// in the same force balance as the original's.
#pragma once

#include "granular/world.hpp"

namespace granular {

struct DensePacking {
  State state;
  Box box;
  WorldSettings world;
  int tiles_x = 1, tiles_y = 1;
  int base_grains = 0;
};

// At least `min_grains` grains (a whole number of tiles, close to square).
DensePacking dense_packing(int min_grains);

}  // namespace granular
