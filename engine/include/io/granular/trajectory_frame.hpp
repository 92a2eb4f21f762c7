// One state of the world, in full precision, as the trajectory formats write it
// (trajectory_formats.hpp): what OVITO, ParaView and ASE read.
//
// Design note. A frame is a copy, so that a writer thread can format and write it
// while the engine steps on (trajectory.hpp). The engine thread only captures the
// state (capture_frame, a copy of its arrays); the contacts are found from those
// positions and velocities on the writer's side (complete_frame: a neighbour list
// of its own, whose sorted partners give the contacts in World::contacts' order),
// and each grain's net force is the sum of exactly those contacts, so a reader can
// check one against the other; it
// is the force the last step used up to the dashpot's choice of velocity
// (DampingVelocity) and leaves out the GUI's poke spring. Particle ids are the
// State index + 1, as in the LAMMPS export's data file.
#pragma once

#include <cstdint>
#include <vector>

#include "granular/contact_law.hpp"
#include "granular/state.hpp"

namespace granular {

class World;

struct FrameContact {
  int i = 0, j = 0;                       // State indices, i < j, i free
  double branch_x = 0.0, branch_y = 0.0;  // x_i - x_j, minimum image
  double force = 0.0;                     // normal force magnitude (docs/physics.md, The contact force)
  double overlap = 0.0;                   // delta > 0
};

struct TrajectoryFrame {
  long long step = 0;
  double time = 0.0;
  double nu = 0.0;       // packing fraction of the box now
  bool relaxed = false;  // a recorded state at rest
  Box box;
  ContactLaw law;                        // the contact law the forces are of
  State state;                           // positions, velocities, radii, masses, kinds
  std::vector<double> fx, fy;            // net contact force, the sum of `contacts`
  std::vector<int> contact_count;        // per particle
  std::vector<std::uint8_t> rattler;     // per particle (wall particles 0)
  std::vector<FrameContact> contacts;
  double skin = 0.3;       // of the world's neighbour list (complete_frame's own)
  bool complete = false;   // contacts, net forces, counts and rattlers filled in
};

// The state now, copied (cheap: no contact search).
TrajectoryFrame capture_frame(const World& world, bool relaxed);
// Fills in the contacts, net forces, contact counts and rattlers of a captured frame.
void complete_frame(TrajectoryFrame& frame);
// Both at once.
TrajectoryFrame make_trajectory_frame(const World& world, bool relaxed);

}  // namespace granular
