// From settings to the initial world: grains drawn or read, placed, walls added,
// the time step chosen from the smallest pair, and the geometry checked.
#pragma once

#include <cstdint>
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

// Throws Error(Scene) listing every problem (drawn grains that would not fit in
// memory among them), Error(Input) for an unreadable initial configuration.
InitialScene build_scene(const Settings& s);

// What building a packing of N drawn grains takes at its peak: 449 MB measured
// for 10^6 grains (the resident set of `granular run periodic` with 10^6 grains
// and 10 steps), rounded up.
inline constexpr int kPeakBytesPerGrain = 500;
// Bytes this process may still take: the system's MemAvailable, or the address
// space limit (ulimit -v) when that is lower.
std::uint64_t available_memory();
// "" when `grains` fit in `available` bytes, else the refusal, naming grains.count.
std::string memory_problem(long long grains, std::uint64_t available);

}  // namespace granular
