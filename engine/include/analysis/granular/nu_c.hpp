// nu_c, the packing fraction of the rigidity (jamming) transition, from a sweep's
// states at rest (docs/physics.md, "What is measured" and "Rest, and counting
// constraints"). Only rows with at_rest = 1 are read: a state that still moves
// has transient "backbones" and wall pressures that disagree.
//
// (a) Isostatic onset. A backbone (rattlers removed repeatedly) is rigid only if it
//     has at least as many contacts as its free directions need (rest.hpp:
//     isostatic_excess >= 0). nu_c is bracketed by the first state whose backbone
//     is rigid and stays rigid in every later state, and the state before it: a
//     backbone that comes and goes under compression is a transient, never the
//     onset. nu_c is the midpoint, +- half the gap.
// (b) Pressure. Just above nu_c the pressure of frictionless harmonic disks grows
//     linearly, P = a (nu - nu_c) (van Hecke 2010). A least-squares line through the
//     first `fit_states` states from the onset on whose P is above `pressure_floor`
//     is extrapolated to P = 0. P is the mean of the two wall pressures with walls,
//     P_virial in a periodic box. When it cannot fit, p_reason says why.
// The combined value is the mean of the two, with the larger of the bracket's
// half-width and half their difference as its uncertainty. nu is the box packing
// fraction of each row (Measurement::nu), the value the protocol's grid meets.
// For nu_c to the precision of a bisection, use the jamming finder (jamming.hpp).
#pragma once

#include <string>
#include <vector>

#include "granular/measurement.hpp"

namespace granular {

struct NuCOptions {
  bool periodic = false;        // use P_virial instead of the wall pressures
  int fit_states = 4;           // states in the pressure fit
  double pressure_floor = 1e-4; // in k_n (force per unit length, x0 = 1): ignore P below this
};

struct NuCEstimate {
  int rows_at_rest = 0, rows_not_at_rest = 0;  // read, and left out
  // (a) onset: nu_c in [z_below, z_above]; z_bracketed is false when the first
  // state at rest is already rigid (then only nu_c <= z_above is known).
  bool z_found = false, z_bracketed = false;
  double z_below = 0.0, z_above = 0.0;
  double z_nu_c = 0.0, z_half_width = 0.0;
  double z_c = 0.0;               // rattler-free Z at the onset state
  double excess_at_onset = 0.0;   // its isostatic_excess
  // (b) pressure fit, P = slope (nu - p_nu_c) over p_states states.
  bool p_found = false;
  int p_states = 0;
  double p_nu_c = 0.0, p_slope = 0.0;
  std::string p_reason;  // why there is no fit, a clause ("" when there is one)
  // Combined.
  bool found = false;
  double nu_c = 0.0, uncertainty = 0.0;  // uncertainty < 0: unknown (pressure only)
  std::string summary;                   // one sentence: the value and how it was found, or why not
};

// The pressure of a row as the estimate uses it.
double row_pressure(const Measurement& m, bool periodic);

// A state whose backbone is rigid: there is one, and it is isostatic or better.
bool rigid_backbone(const Measurement& m);

NuCEstimate estimate_nu_c(const std::vector<Measurement>& rows, const NuCOptions& options = {});

}  // namespace granular
