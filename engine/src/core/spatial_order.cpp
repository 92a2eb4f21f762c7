#include "spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace granular {

void sort_spatially(State& s, const Box& box) {
  const int n = s.n_free;
  if (n < 2) return;
  const double cell = 2.0 * s.radius.head(n).maxCoeff();
  const double y0 = box.periodic_y ? 0.0 : s.y.head(n).minCoeff();
  const long long nx = std::max(1LL, static_cast<long long>(std::floor(box.width / cell)));
  std::vector<long long> key(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const long long cx = std::min(nx - 1, static_cast<long long>(s.x[i] / cell));
    const long long cy = static_cast<long long>((s.y[i] - y0) / cell);
    key[i] = cy * nx + cx;
  }
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  auto permute = [&](Eigen::ArrayXd& a) {
    Eigen::ArrayXd head(n);
    for (int k = 0; k < n; ++k) head[k] = a[order[k]];
    a.head(n) = head;
  };
  for (Eigen::ArrayXd* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.radius, &s.mass, &s.inv_mass}) permute(*a);
  // kind of free grains is Free throughout: nothing to permute.
}

}  // namespace granular
