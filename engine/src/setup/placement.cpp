#include "placement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "granular/error.hpp"
#include "neighbour_list.hpp"
#include "spatial_order.hpp"

namespace granular {

void place_grains(State& s, const Box& box, std::uint64_t seed) {
  const int n = s.n_free;
  if (n == 0) return;
  std::mt19937_64 gen(seed ^ 0x9E3779B97F4A7C15ull);  // a stream apart from the radii's
  auto uniform01 = [&]() { return static_cast<double>(gen() >> 11) / 9007199254740992.0; };

  const double W = box.width;
  const double r_max = s.radius.head(n).maxCoeff();
  double y_lo = 0.0, y_hi = box.height;
  if (!box.periodic_y) {
    y_lo = box.y_bottom + box.wall_radius;  // grain surfaces may touch the wall disks' tops
    y_hi = box.y_top - box.wall_radius;
  }
  const double cell = 2.0 * r_max;
  const int nx = std::max(1, static_cast<int>(std::floor(W / cell)));
  const int ny = std::max(1, static_cast<int>(std::floor((y_hi - y_lo) / cell)));
  const double cx = W / nx, cy = (y_hi - y_lo) / ny;
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(nx) * ny);

  // Largest first: the big grains find room while the box is empty.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s.radius[a] > s.radius[b]; });

  constexpr int kTries = 20000;
  int placed = 0;
  for (int i : order) {
    const double r = s.radius[i];
    const double lo = box.periodic_y ? 0.0 : y_lo + r;
    const double hi = box.periodic_y ? box.height : y_hi - r;
    bool ok = false;
    for (int t = 0; t < kTries && !ok && hi > lo; ++t) {
      const double x = uniform01() * W;
      const double y = lo + uniform01() * (hi - lo);
      const int ix = std::min(nx - 1, static_cast<int>(x / cx));
      const int iy = std::min(ny - 1, static_cast<int>((y - y_lo) / cy));
      ok = true;
      for (int dy = -1; dy <= 1 && ok; ++dy) {
        int jy = iy + dy;
        if (box.periodic_y) jy = (jy + ny) % ny;
        else if (jy < 0 || jy >= ny) continue;
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          const int jx = (ix + dx + nx) % nx;
          for (int j : cells[static_cast<std::size_t>(jy) * nx + jx]) {
            const double ddx = minimum_image(x - s.x[j], W);
            double ddy = y - s.y[j];
            if (box.periodic_y) ddy = minimum_image(ddy, box.height);
            const double reach = r + s.radius[j];
            if (ddx * ddx + ddy * ddy < reach * reach) {
              ok = false;
              break;
            }
          }
        }
      }
      if (ok) {
        s.x[i] = x;
        s.y[i] = y;
        cells[static_cast<std::size_t>(iy) * nx + ix].push_back(i);
      }
    }
    if (!ok) {
      throw Error(ErrorKind::Scene,
                  fmt::format("grains.count: could not place grain {} of {} (radius {:.4g}) without overlap after {} "
                              "tries ({} placed). Lower grains.placement_packing, lower grains.count or widen "
                              "box.width.",
                              placed + 1, n, r, kTries, placed));
    }
    ++placed;
  }
  s.vx.head(n).setZero();
  s.vy.head(n).setZero();
  sort_spatially(s, box);
}

}  // namespace granular
