#include "walls.hpp"

#include <algorithm>
#include <cmath>

namespace granular {

int wall_particles_per_row(double width, double spacing) {
  return std::max(1, static_cast<int>(std::lround(width / spacing)));
}

void append_wall_rows(State& s, const Box& box, double spacing, double wall_mass) {
  const int per_row = wall_particles_per_row(box.width, spacing);
  const double pitch = box.width / per_row;
  const int n0 = s.size();
  State out;
  out.resize(n0 + 2 * per_row);
  out.x.head(n0) = s.x;
  out.y.head(n0) = s.y;
  out.vx.head(n0) = s.vx;
  out.vy.head(n0) = s.vy;
  out.radius.head(n0) = s.radius;
  out.mass.head(n0) = s.mass;
  out.inv_mass.head(n0) = s.inv_mass;
  std::copy(s.kind.begin(), s.kind.end(), out.kind.begin());
  out.n_free = s.n_free;
  for (int row = 0; row < 2; ++row) {
    for (int k = 0; k < per_row; ++k) {
      const int i = n0 + row * per_row + k;
      out.x[i] = (k + 0.5) * pitch;
      out.y[i] = row == 0 ? box.y_bottom : box.y_top;
      out.radius[i] = box.wall_radius;
      out.mass[i] = wall_mass;  // used in m_ij of free-wall pairs (docs/physics.md, Boundaries)
      out.inv_mass[i] = 0.0;    // never integrated
      out.kind[i] = row == 0 ? GrainKind::Bottom : GrainKind::Top;
    }
  }
  s = std::move(out);
}

void move_top_wall(State& s, Box& box, double y_top) {
  box.y_top = y_top;
  for (int i = s.n_free; i < s.size(); ++i)
    if (s.kind[i] == GrainKind::Top) s.y[i] = y_top;
}

void shift_top_wall(State& s, const Box& box, double dx) {
  for (int i = s.n_free; i < s.size(); ++i)
    if (s.kind[i] == GrainKind::Top) {
      const double x = s.x[i] + dx;
      s.x[i] = x - box.width * std::floor(x / box.width);
    }
}

WallLoad wall_load(const State& s) {
  WallLoad w;
  for (int i = s.n_free; i < s.size(); ++i) {
    if (s.kind[i] == GrainKind::Top) {
      w.top += s.fy[i];
      w.top_x += s.fx[i];
    } else {
      w.bottom -= s.fy[i];
    }
  }
  return w;
}

}  // namespace granular
