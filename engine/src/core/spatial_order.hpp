// Memory order that follows space: free grains sorted by the cell they sit in
// (rows of cells one neighbour cutoff wide), so that the partners of a grain lie
// near it in every array and the force pass streams through cache. Applied to
// generated placements (the grains' indices have no meaning before), never to a
// user's configuration file, whose order is theirs.
#pragma once

#include "granular/state.hpp"

namespace granular {

void sort_spatially(State& s, const Box& box);

}  // namespace granular
