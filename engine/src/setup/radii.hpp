// Seeded polydisperse radii and the mass rule (docs/physics.md, Grains).
#pragma once

#include <vector>

#include "granular/settings.hpp"

namespace granular {

// Radii from N(mean, sd), draws outside [min, max] redrawn. The generator is
// std::mt19937_64 (its output sequence is fixed by the standard) and the normal
// deviates come from our own Marsaglia polar method, because
// std::normal_distribution is implementation-defined: the same seed gives the same
// radii on every machine and library.
std::vector<double> draw_radii(const RadiusDistribution& d, int count);

// The one place the mass of a grain is decided.
inline double grain_mass(double radius, double mean_radius, MassRule rule) {
  return rule == MassRule::Area ? (radius / mean_radius) * (radius / mean_radius)
                                : radius / (mean_radius * mean_radius);
}

}  // namespace granular
