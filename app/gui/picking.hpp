// What is under the mouse: the grain that contains a point, the contact nearest
// it. Both look through the periodic seams (render/periodic.hpp: x, and y in a
// periodic box), as the drawing shows the images there.
#pragma once

#include <optional>

#include "granular/snapshot.hpp"

namespace granular::gui {

// The particle whose disk contains (x, y) in world units, or -1.
int pick_grain(const Snapshot& s, double x, double y);

// The contact whose segment passes nearest (x, y), within max_distance.
std::optional<SnapshotContact> pick_contact(const Snapshot& s, double x, double y, double max_distance);

// The contact between particles i and j in s, as it is now, or none once they
// no longer touch (a selection follows the snapshots with it).
std::optional<SnapshotContact> find_contact(const Snapshot& s, int i, int j);

// How far particle i has moved from (x, y), the nearest image (a grain pulled
// across a periodic seam has moved by what it travelled, not by a period).
double displacement(const Snapshot& s, int i, double x, double y);

}  // namespace granular::gui
