#include "render/ticks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace granular::render {

double tick_step(double span, int target) {
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string tick_label(double v, double step) {
  const int decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  if (v == 0) return "0";
  if (step >= 1e-4 && std::abs(v) < 1e6) return fmt::format("{:.{}f}", v, std::max(0, decimals));
  return fmt::format("{:.2g}", v);
}

std::vector<double> linear_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double step = tick_step(hi - lo, target);
  // Whole multiples, computed from the index so that 0.1 + 0.2 never shows as 0.30000000000000004.
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) t.push_back(k * step);
  return t;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> t;
  if (!(lo > 0) || !(hi > lo) || !std::isfinite(hi)) return t;
  const bool fine = std::log10(hi / lo) < 3.0;
  for (int e = static_cast<int>(std::floor(std::log10(lo))); e <= static_cast<int>(std::ceil(std::log10(hi))); ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      if (m != 1.0 && !fine) continue;
      const double v = m * std::pow(10.0, e);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) t.push_back(v);
    }
  return t;
}

std::string log_tick_label(double v) {
  const int e = static_cast<int>(std::floor(std::log10(v) + 1e-9));
  const double m = v / std::pow(10.0, e);
  const int mi = static_cast<int>(std::lround(m));
  if (e >= 0 && e <= 3) return fmt::format("{}", static_cast<long long>(std::lround(v)));
  if (e == -1) return fmt::format("{:g}", mi / 10.0);
  return mi == 1 ? fmt::format("1e{}", e) : fmt::format("{}e{}", mi, e);
}

}  // namespace granular::render
