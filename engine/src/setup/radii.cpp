#include "radii.hpp"

#include <cmath>
#include <random>

namespace granular {
namespace {

// Uniform in (-1, 1) from the top 53 bits: exact and portable.
double uniform_pm1(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

}  // namespace

std::vector<double> draw_radii(const RadiusDistribution& d, int count) {
  std::mt19937_64 gen(d.seed);
  std::vector<double> radii;
  radii.reserve(static_cast<std::size_t>(count));
  double spare = 0.0;
  bool has_spare = false;
  auto normal = [&]() {
    if (has_spare) {
      has_spare = false;
      return spare;
    }
    double u, v, s;
    do {
      u = uniform_pm1(gen);
      v = uniform_pm1(gen);
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare = v * f;
    has_spare = true;
    return u * f;
  };
  while (static_cast<int>(radii.size()) < count) {
    const double r = d.sd > 0.0 ? d.mean + d.sd * normal() : d.mean;
    if (r >= d.min && r <= d.max) radii.push_back(r);  // redraw outside the seed's range
  }
  return radii;
}

}  // namespace granular
