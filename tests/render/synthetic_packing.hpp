// Snapshots of dense random packings made without the engine's dynamics: grains
// on a jittered triangular lattice with random radii, contacts where disks
// overlap, forces from the overlap (k_n = 1). Nothing is relaxed: these exist to
// be drawn (tests/render, bench_render) and are the same on every machine (own
// generator, no std distributions).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "granular/snapshot.hpp"

namespace granular::render::testing {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  std::uint64_t s_;
};

// About n free grains of mean radius 0.5 in a cell of aspect width / height, between
// rough walls (periodic in x) or fully periodic.
inline Snapshot synthetic_packing(int n, bool periodic_y, std::uint64_t seed, double aspect = 16.0 / 9.0) {
  SplitMix64 rng(seed);
  const double a = 1.0;  // lattice spacing = mean diameter
  const double row_h = a * std::sqrt(3.0) / 2.0;
  int cols = std::max(2, static_cast<int>(std::lround(std::sqrt(n * aspect * row_h / a))));
  int rows = std::max(2, (n + cols - 1) / cols);
  if (periodic_y && rows % 2) ++rows;  // the lattice tiles a periodic y only with an even row count
  Snapshot s;
  s.periodic_y = periodic_y;
  s.width = static_cast<float>(cols * a);
  const double wall_r = 0.5;
  const double y0 = periodic_y ? 0.0 : wall_r + 0.5 * row_h;  // first row's centre line
  s.height = static_cast<float>(periodic_y ? rows * row_h : (rows - 1) * row_h + 2 * (wall_r + 0.5 * row_h));
  s.y_bottom = 0.0f;
  s.y_top = s.height;
  s.wall_radius = static_cast<float>(wall_r);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      double x = (c + 0.5 * (r % 2) + 0.5) * a + (rng.uniform() - 0.5) * 0.12 * a;
      x = std::fmod(x + s.width, static_cast<double>(s.width));
      const double y = y0 + r * row_h + (rng.uniform() - 0.5) * 0.12 * a;
      s.x.push_back(static_cast<float>(x));
      s.y.push_back(static_cast<float>(y));
      s.radius.push_back(static_cast<float>(0.5 * a * (0.9 + 0.2 * rng.uniform())));
      s.kind.push_back(GrainKind::Free);
    }
  s.n_free = static_cast<int>(s.x.size());
  if (!periodic_y) {
    for (int side = 0; side < 2; ++side)
      for (int c = 0; c < cols; ++c) {
        s.x.push_back(static_cast<float>(c + 0.5));
        s.y.push_back(side == 0 ? s.y_bottom : s.y_top);
        s.radius.push_back(static_cast<float>(wall_r));
        s.kind.push_back(side == 0 ? GrainKind::Bottom : GrainKind::Top);
      }
  }
  const int total = static_cast<int>(s.x.size());
  // Contacts from a cell list (cells of one largest diameter), minimum image.
  const double cell = 2 * 0.5 * a * 1.12;
  const int ncx = std::max(1, static_cast<int>(s.width / cell));
  const double span_y = periodic_y ? s.height : s.height + 2.0;
  const double base_y = periodic_y ? 0.0 : -1.0;
  const int ncy = std::max(1, static_cast<int>(span_y / cell));
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(ncx) * ncy);
  auto cell_of = [&](int i) {
    const int cx = std::min(ncx - 1, static_cast<int>(s.x[i] / s.width * ncx));
    const int cy = std::clamp(static_cast<int>((s.y[i] - base_y) / span_y * ncy), 0, ncy - 1);
    return std::pair{cx, cy};
  };
  for (int i = 0; i < total; ++i) {
    auto [cx, cy] = cell_of(i);
    cells[static_cast<std::size_t>(cy) * ncx + cx].push_back(i);
  }
  s.contact_count.assign(total, 0);
  std::vector<double> fx(total, 0.0), fy(total, 0.0);
  auto image = [](double d, double L) { return d > 0.5 * L ? d - L : d < -0.5 * L ? d + L : d; };
  for (int i = 0; i < s.n_free; ++i) {
    auto [cx, cy] = cell_of(i);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int nx = cx + dx, ny = cy + dy;
        nx = (nx + ncx) % ncx;
        if (periodic_y)
          ny = (ny + ncy) % ncy;
        else if (ny < 0 || ny >= ncy)
          continue;
        if ((ncx < 3 && dx != 0) || (periodic_y && ncy < 3 && dy != 0)) continue;
        for (int j : cells[static_cast<std::size_t>(ny) * ncx + nx]) {
          if (j <= i && j < s.n_free) continue;
          const double bx = image(s.x[i] - s.x[j], s.width);
          const double by = periodic_y ? image(s.y[i] - s.y[j], s.height) : s.y[i] - s.y[j];
          const double d = std::hypot(bx, by), overlap = s.radius[i] + s.radius[j] - d;
          if (overlap <= 0) continue;
          SnapshotContact c;
          c.i = i;
          c.j = j;
          c.force = static_cast<float>(overlap);
          c.xi = s.x[i];
          c.yi = s.y[i];
          c.xj = static_cast<float>(s.x[i] - bx);
          c.yj = static_cast<float>(s.y[i] - by);
          s.contacts.push_back(c);
          ++s.contact_count[i];
          ++s.contact_count[j];
          fx[i] += overlap * bx / d;
          fy[i] += overlap * by / d;
          fx[j] -= overlap * bx / d;
          fy[j] -= overlap * by / d;
          s.max_force = std::max(s.max_force, c.force);
        }
      }
  }
  s.force_sum.resize(total);
  for (int i = 0; i < total; ++i) s.force_sum[i] = static_cast<float>(std::hypot(fx[i], fy[i]));
  s.rattler.resize(s.n_free);
  double area = 0;
  long long ends = 0;
  for (int i = 0; i < s.n_free; ++i) {
    s.rattler[i] = s.contact_count[i] < 3;
    area += M_PI * s.radius[i] * s.radius[i];
    ends += s.contact_count[i];
  }
  s.nu = area / (s.width * (periodic_y ? s.height : s.height - 2 * wall_r));
  s.z = static_cast<double>(ends) / s.n_free;
  s.z_rattler_free = s.z;
  s.pressure = 0.0123;
  s.step = 123456;
  return s;
}

}  // namespace granular::render::testing
