#include "dilute_gas.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace granular {

DiluteGas dilute_gas(int min_grains, double nu, double speed, std::uint64_t seed) {
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(min_grains)))));
  const int n = side * side;
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> radius(0.4, 0.6), unit(-1.0, 1.0);
  std::normal_distribution<double> kick(0.0, speed);
  DiluteGas g;
  State& s = g.state;
  s.resize(n);
  s.n_free = n;
  double area = 0.0;
  for (int i = 0; i < n; ++i) {
    s.radius[i] = radius(gen);
    s.mass[i] = 4.0 * s.radius[i] * s.radius[i];
    s.inv_mass[i] = 1.0 / s.mass[i];
    area += std::acos(-1.0) * s.radius[i] * s.radius[i];
  }
  g.box.periodic_y = true;
  g.box.width = g.box.height = std::sqrt(area / nu);
  // Lattice spacing a >= 1.62 at nu = 0.3 for radii up to 0.6: a jitter of 0.1 a
  // either way leaves every pair apart.
  const double a = g.box.width / side;
  for (int i = 0; i < n; ++i) {
    s.x[i] = ((i % side) + 0.5) * a + 0.1 * a * unit(gen);
    s.y[i] = ((i / side) + 0.5) * a + 0.1 * a * unit(gen);
    s.vx[i] = kick(gen), s.vy[i] = kick(gen);
  }
  return g;
}

}  // namespace granular
