// From settings to the initial world: grains drawn or read, placed, walls added,
// the time step chosen from the smallest pair, and the geometry checked.
#pragma once

#include <string>
#include <vector>

#include "granular/settings.hpp"
#include "granular/world.hpp"

namespace granular {

struct StabilityInfo {
  double t_col_smallest = 0.0;  // of the pair with the smallest reduced mass
  double t_col_heaviest = 0.0;  // of the heaviest pair (the slowest contact)
  double dt = 0.0;              // the step the scene runs with
  double dt_max = 0.0;          // refused above this (see stability_bound)
  double m_ij_min = 0.0, m_ij_max = 0.0;
};

struct InitialScene {
  State state;
  Box box;
  WorldSettings world;
  StabilityInfo stability;
  std::vector<std::string> warnings;  // allowed but worth saying (overdamping, gamma = 0, ...)
};

// Throws Error(Scene) listing every problem, Error(Input) for an unreadable
// initial configuration.
InitialScene build_scene(const Settings& s);

// The Verlet stability bound for the stiffest pair, 2 / omega0, and for the
// dashpot, 1 / gamma_n (explicit in the velocity). Refused above min of the two.
double stability_bound(double k_n, double gamma_n, double m_ij_min);

}  // namespace granular
