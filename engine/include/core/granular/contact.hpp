// One touching pair as the observables, the drawing and the Python module see
// it (World::contacts()); the force kernel that finds them is private to the
// core (forces.hpp beside its sources).
#pragma once

namespace granular {

// One touching pair, for observables and drawing.
struct Contact {
  int i = 0, j = 0;      // i < j, i free
  double overlap = 0.0;  // delta > 0
  double force = 0.0;    // normal force magnitude along n (docs/physics.md, The contact force), >= 0 when clamped
  double nx = 0.0, ny = 0.0;  // n = (x_i - x_j) / r_ij, minimum image
  double branch_x = 0.0, branch_y = 0.0;  // x_i - x_j, minimum image
};

}  // namespace granular
