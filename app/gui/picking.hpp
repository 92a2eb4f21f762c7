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

}  // namespace granular::gui
