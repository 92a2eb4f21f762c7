// nu_c, the packing fraction of the rigidity (jamming) transition, from a sweep's
// relaxed states (physics.md, "What is measured": from the onset of the
// rattler-free Z and of the pressure).
//
// (a) Rattler-free Z. Below nu_c every grain is a rattler (fewer than 3 contacts,
//     removed repeatedly) and Z_rattler_free is 0; the first relaxed state with a
//     rigid backbone (Z_rattler_free >= 3, i.e. fewer rattlers than free grains)
//     is above nu_c and the state before it is below, so nu_c is the midpoint of
//     the two, +- half the gap.
// (b) Pressure. Just above nu_c the pressure of frictionless harmonic disks grows
//     linearly, P = a (nu - nu_c). A least-squares line through the first
//     `fit_states` states at or above the onset whose P is above `pressure_floor`
//     (so that a residual pressure of a not-quite-relaxed loose state is not
//     fitted) is extrapolated to P = 0. P is the mean of the top and bottom wall
//     pressures with walls, P_virial in a periodic box.
// The combined value is the mean of the two, with the larger of the Z bracket's
// half-width and half their difference as its uncertainty. nu is the box packing
// fraction of each row (Measurement::nu), the value the protocol's grid meets.
#pragma once

#include <string>
#include <vector>

#include "granular/observables.hpp"

namespace granular {

struct NuCOptions {
  bool periodic = false;        // use P_virial instead of the wall pressures
  int fit_states = 4;           // states in the pressure fit
  double pressure_floor = 1e-4; // in k_n (force per unit length, x0 = 1): ignore P below this
};

struct NuCEstimate {
  // (a) Z onset: nu_c in [z_below, z_above]; z_bracketed is false when the first
  // recorded state is already rigid (then only nu_c <= z_above is known).
  bool z_found = false, z_bracketed = false;
  double z_below = 0.0, z_above = 0.0;
  double z_nu_c = 0.0, z_half_width = 0.0;
  // (b) pressure fit, P = slope (nu - p_nu_c) over p_states states.
  bool p_found = false;
  int p_states = 0;
  double p_nu_c = 0.0, p_slope = 0.0;
  // Combined.
  bool found = false;
  double nu_c = 0.0, uncertainty = 0.0;  // uncertainty < 0: unknown (pressure only)
  std::string summary;                   // one sentence: the value and how it was found, or why not
};

// The pressure of a row as the estimate uses it.
double row_pressure(const Measurement& m, bool periodic);

NuCEstimate estimate_nu_c(const std::vector<Measurement>& rows, const NuCOptions& options = {});

}  // namespace granular
