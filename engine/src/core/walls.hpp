// Rough walls of particles (docs/physics.md, Boundaries): a row along the
// bottom at y_bottom and one along the top at y_top. They are never integrated and
// never interact with each other; the top row moves only by the protocol.
#pragma once

#include "granular/state.hpp"
#include "granular/world.hpp"  // WallLoad

namespace granular {

// Number of wall particles per row for a width and a nominal spacing: the spacing is
// adjusted so that a whole number of particles fits the period.
int wall_particles_per_row(double width, double spacing);

// Appends the two rows to a state holding only free grains.
void append_wall_rows(State& s, const Box& box, double spacing, double wall_mass);

// Moves the top row to y_top (both in the state and the box).
void move_top_wall(State& s, Box& box, double y_top);

// Moves the top row along x by dx (wrapped into the period).
void shift_top_wall(State& s, const Box& box, double dx);

// From the forces already accumulated on the wall particles.
WallLoad wall_load(const State& s);

}  // namespace granular
