// A fixed, named dilute scene for benchmarks and tests, the counterpart of
// dense_packing.hpp: grains whose contacts begin and end all the time.
#pragma once

#include <cstdint>

#include "granular/state.hpp"

namespace granular {

struct DiluteGas {
  State state;
  Box box;
};

// n_side^2 grains (n_side = ceil(sqrt(min_grains))) of radii uniform in
// [0.4, 0.6] and mass (R / 0.5)^2, on a jittered square lattice in a periodic box
// at packing fraction nu <= 0.3 (no two overlap), with normal random velocity
// components of deviation `speed`; seeded, the same on every machine.
DiluteGas dilute_gas(int min_grains, double nu = 0.3, double speed = 0.1, std::uint64_t seed = 3);

}  // namespace granular
