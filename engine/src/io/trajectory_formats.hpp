// The file formats other tools read a frame in (README, Trajectories):
//
//   extended XYZ   one frame per file; OVITO and ASE read it. The comment line holds
//                  the cell (Lattice, Origin, pbc), the step, time, nu and whether the
//                  state is at rest; the columns are id, type, kind, pos, velo,
//                  forces, radius, mass, contacts, rattler.
//   VTK PolyData   (.vtp, XML, base64 binary; ParaView reads it, the .pvd index
//                  strings frames into a time series): grains as points with their
//                  data, contacts as lines with their force and overlap. A contact
//                  across a periodic seam ends at an image of its grain, an extra
//                  point whose `image` value is 1 (0 for the grains themselves).
//   dump local     LAMMPS's `dump local` layout (ITEM: TIMESTEP, NUMBER OF ENTRIES,
//                  BOX BOUNDS, ENTRIES), one row per contact: index, id1, id2, the
//                  branch vector dx dy, force, overlap; OVITO's Load trajectory
//                  modifier reads it as bonds.
//
// Numbers are written exactly: the shortest decimal text that reads back to the
// same double (text formats), or the doubles' bytes (VTK).
#pragma once

#include <string>
#include <vector>

#include "granular/trajectory_frame.hpp"

namespace granular {

void append_extxyz(std::string& out, const TrajectoryFrame& f);
void append_vtp(std::string& out, const TrajectoryFrame& f);
void append_dump_local(std::string& out, const TrajectoryFrame& f);

// The .pvd index of a VTK time series: one DataSet per (time, file).
struct PvdEntry {
  double time = 0.0;
  std::string file;  // relative to the .pvd
};
std::string pvd_text(const std::vector<PvdEntry>& entries);
// The time a .vtp this program wrote gives in its TimeValue field, read from the
// start of its text; false when there is none.
bool vtp_time_value(const std::string& head, double& time);

}  // namespace granular
