// Elastic moduli by finite strain: the independent check of the linear response
// (moduli.hpp). The state is deformed by +-e (periodic: the cell, a simple shear
// through Lees-Edwards images; walls: the top row moved), relaxed by FIRE to
// certified rest at a tight force tolerance, and the change of the measured
// stress (the springs' virial) or wall load is divided by the strain (central
// differences, so the error is O(e^2) plus the relaxation's).
#pragma once

#include <cmath>

#include "granular/world.hpp"

namespace granular {

struct FiniteStrainOptions {
  double strain = 1e-5;            // e, or the wall displacement in x0
  double force_tolerance = 1e-10;  // of the certificate each deformed state meets (FIRE stalls near 1e-10 on low-pressure walled states)
  long long max_relax_steps = 2'000'000;
};

struct FiniteStrainModuli {
  double bulk = NAN, shear_simple = NAN, shear_pure = NAN;        // periodic
  double wall_normal_stiffness = NAN, wall_shear_stiffness = NAN;  // walls, per unit length
  long long relax_steps = 0;
};

// From a world at rest (its masses do not matter: FIRE runs with one inertia).
// Throws Error(Relaxation) when a deformed state does not reach rest.
FiniteStrainModuli finite_strain_moduli(const World& at_rest, const FiniteStrainOptions& options = {});

}  // namespace granular
