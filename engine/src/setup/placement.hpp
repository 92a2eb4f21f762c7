// The protocol's first step (docs/physics.md, The protocol): free grains placed without
// overlap, at rest, in a tall box at low packing.
#pragma once

#include <cstdint>
#include <vector>

#include "granular/state.hpp"

namespace granular {

// Random sequential placement of the given radii in the box (between the wall rows
// with rough walls, anywhere in a periodic box), seeded. Throws Error(Scene) naming
// the grain and the fix when a grain cannot be placed.
void place_grains(State& free_grains, const Box& box, std::uint64_t seed);

}  // namespace granular
