#include "gui/picking.hpp"

#include <algorithm>
#include <cmath>

#include "render/periodic.hpp"

namespace granular::gui {
namespace {

render::Periodicity cell_of(const Snapshot& s) { return {s.width, s.periodic_y, s.height}; }

}  // namespace

int pick_grain(const Snapshot& s, double x, double y) {
  const render::Periodicity cell = cell_of(s);
  for (int i = 0; i < static_cast<int>(s.x.size()); ++i) {
    const double dx = cell.dx(x, s.x[i]), dy = cell.dy(y, s.y[i]);
    if (dx * dx + dy * dy < static_cast<double>(s.radius[i]) * s.radius[i]) return i;
  }
  return -1;
}

std::optional<SnapshotContact> pick_contact(const Snapshot& s, double x, double y, double max_distance) {
  const render::Periodicity cell = cell_of(s);
  std::optional<SnapshotContact> best;
  double best_d = max_distance;
  for (const SnapshotContact& c : s.contacts) {
    // The segment as drawn from i (j as seen from i), and the point brought to the
    // image nearest i.
    const double px = c.xi + cell.dx(x, c.xi), py = c.yi + cell.dy(y, c.yi);
    const double ex = c.xj - c.xi, ey = c.yj - c.yi, len2 = ex * ex + ey * ey;
    const double t = len2 > 0 ? std::clamp(((px - c.xi) * ex + (py - c.yi) * ey) / len2, 0.0, 1.0) : 0.0;
    const double d = std::hypot(px - (c.xi + t * ex), py - (c.yi + t * ey));
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

std::optional<SnapshotContact> find_contact(const Snapshot& s, int i, int j) {
  for (const SnapshotContact& c : s.contacts)
    if ((c.i == i && c.j == j) || (c.i == j && c.j == i)) return c;
  return std::nullopt;
}

double displacement(const Snapshot& s, int i, double x, double y) {
  if (i < 0 || i >= static_cast<int>(s.x.size())) return 0.0;
  const render::Periodicity cell = cell_of(s);
  return std::hypot(cell.dx(s.x[i], x), cell.dy(s.y[i], y));
}

}  // namespace granular::gui
