// A picture's worth of the world as plain data: what the renderer, the GUI and
// the headless PNG path draw. Made only when someone will draw it.
#pragma once

#include <cstdint>
#include <vector>

#include "granular/state.hpp"

namespace granular {

class World;

struct SnapshotContact {
  int i = 0, j = 0;      // particle indices, i free
  float force = 0.0f;    // normal force magnitude (docs/physics.md, The contact force)
  // End points: i's centre, and j's centre as seen from i (minimum image), so the
  // segment is short; across the periodic seam it pokes out of the cell, and the
  // renderer draws it again shifted by the period.
  float xi = 0, yi = 0, xj = 0, yj = 0;
};

struct Snapshot {
  // The cell: x in [0, width); y between the wall rows (walls) or in [0, height).
  bool periodic_y = false;
  float width = 0, height = 0, y_bottom = 0, y_top = 0, wall_radius = 0.5f;
  int n_free = 0;
  std::vector<float> x, y, radius;
  std::vector<GrainKind> kind;
  std::vector<std::uint16_t> contact_count;  // per particle
  std::vector<float> force_sum;              // per particle: |sum of contact forces|
  std::vector<std::uint8_t> rattler;         // per free grain (empty unless asked)
  std::vector<SnapshotContact> contacts;
  float max_force = 0.0f;
  // The text line.
  double nu = 0, z = 0, z_rattler_free = 0, pressure = 0, time = 0;
  long long step = 0;
};

struct SnapshotOptions {
  bool contacts = true;
  bool rattlers = false;  // rattler status and rattler-free Z (costs a graph pass)
};

Snapshot make_snapshot(const World& world, const SnapshotOptions& options = {});

}  // namespace granular
