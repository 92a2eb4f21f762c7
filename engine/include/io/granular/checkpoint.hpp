// Checkpoints: a running experiment saved to one binary file, resumed bit-exactly.
//
// Design note. A resumed run must write the same CSV, byte for byte, as one that
// never stopped. The neighbour list's sorted partners make the force sums
// independent of when the list was built, so positions, velocities, the box, the
// counters, the protocol state and the forces (which World keeps on resume rather
// than recompute, World's restoring constructor) are enough, at any step.
//
// File format, version 2 (all integers int64/uint64 and all doubles IEEE-754
// binary64, little-endian, whatever the host):
//   "GRANCKPT"            8 bytes, magic
//   version               uint32 (= kCheckpointVersion)
//   section count         uint32
//   payload length        uint64, bytes that follow up to the checksum
//   payload               sections, each: tag (4 ASCII bytes), length (uint64),
//                         body of that many bytes; in this order:
//     SCEN  the effective scene as TOML (scene_to_toml), string
//     OUTP  results CSV path, dump path, then [names] the scene's name and
//           grains.initial_configuration; strings, the bytes as given. SCEN is TOML,
//           which holds only UTF-8: a legal file name such as Latin-1 "r\xe9sultats"
//           is written there with '?' for each byte that is not UTF-8, and these
//           four are the truth; then [trajectory] the trajectory folder (string),
//           format (0 extxyz, 1 vtk) and interval in steps (0: recorded states)
//     WRLD  dt, k_n, gamma_n, non_attractive, damping velocity, skin, then
//           [contact onset] time.contact_onset (0 step, 1 crossing): the live world
//           settings, re-derived from SCEN on resume and checked against these
//     STAT  n, n_free, then x, y, vx, vy, fx, fy, radius, mass, inv_mass (n doubles
//           each), then kind (n bytes: 0 free, 1 bottom, 2 top)
//     BOX_  periodic_y, width, height, y_bottom, y_top, wall_radius
//     CNTR  time, steps, ledger (initial, external_work, dissipated, kinetic,
//           potential), last_dissipation
//     PROT  grid_index, relax_steps, rows_recorded, done, direction, holding, then
//           the relaxation's
//           progress (relaxation.hpp): phase, next_check, interval, force_scale,
//           FIRE's dt, dt_max, dt_min, alpha, positive_steps, resets, steps,
//           since_reset
//     ROWS  row count, fields per row (28), then every Measurement field in
//           measurement_fields() order (integers as int64, the rest as doubles)
//   checksum              uint64, FNV-1a-64 over the payload bytes
// A string is its byte length (uint64) and its bytes.
// The groups in [brackets] came after the first version 2 files, each at the end
// of its section: [names] with names that are not UTF-8, [trajectory] with
// output.trajectory, [contact onset] with time.contact_onset. They are always
// written; a file whose section ends where a group begins is older and reads with
// the group's defaults (checkpoint.cpp, Added).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/settings.hpp"

namespace granular {

inline constexpr unsigned kCheckpointVersion = 2;

struct Checkpoint {
  Settings settings;       // the effective scene (what SCEN parses to)
  std::string scene_toml;  // scene_to_toml(settings), as stored (strings made UTF-8, see OUTP)
  OutputSettings output;   // where the results CSV and the dump go
  WorldSettings world;     // the live world settings when it was taken
  State state;
  Box box;
  World::Counters counters;
  ProtocolState protocol;
  std::vector<Measurement> rows;
  bool raw_strings = false;  // OUTP held the name and initial configuration (read side)
};

// The experiment as it is now: its settings, live changes included
// (Experiment::set_parameter keeps them the truth), so resuming re-derives the same
// world; a relative grains.initial_configuration is made absolute, so that a resume
// from another folder finds it.
Checkpoint make_checkpoint(const Experiment& e, const OutputSettings& output);

// Whole or absent (atomic_file.hpp): a crash mid-write leaves the previous
// checkpoint whole. Throws Error(Output) naming the path and the fix.
void write_checkpoint(const std::string& path, const Checkpoint& c);
// Validates magic, version, section tags and lengths and the checksum. A missing,
// truncated or corrupt file throws Error(Input) naming the file, what is wrong and
// the fix.
Checkpoint read_checkpoint(const std::string& path);

// The checksum over a payload (FNV-1a-64), for tests and fuzzers that forge files.
std::uint64_t checkpoint_checksum(const char* data, std::size_t n);

// The bytes of the file (for tests and for writing elsewhere).
std::string serialize_checkpoint(const Checkpoint& c);
// `source_name` names the file in messages.
Checkpoint parse_checkpoint(const std::string& bytes, const std::string& source_name);

// The experiment restored: the scene re-built (validation, dt, limits) and the
// world, counters, protocol and rows as saved. Throws Error(Input) when the
// re-derived world settings differ from the stored ones (for example a
// grains.initial_configuration file that changed since: dt comes from its grains).
std::unique_ptr<Experiment> resume(const Checkpoint& c);

}  // namespace granular
