// From settings to the initial world: grains drawn or read, placed, walls added,
// the time step chosen from the smallest pair, and the geometry checked.
#pragma once

#include <string>
#include <vector>

#include "granular/settings.hpp"
#include "granular/stability.hpp"
#include "granular/world.hpp"

namespace granular {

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

}  // namespace granular
