#include "render/ticks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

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

std::string log_tick_label(double v) {
  const int e = static_cast<int>(std::floor(std::log10(v) + 1e-9));
  const double m = v / std::pow(10.0, e);
  const int mi = static_cast<int>(std::lround(m));
  if (e >= 0 && e <= 3) return fmt::format("{}", static_cast<long long>(std::lround(v)));
  if (e == -1) return fmt::format("{:g}", mi / 10.0);
  return mi == 1 ? fmt::format("1e{}", e) : fmt::format("{}e{}", mi, e);
}

bool place_labels(std::vector<AxisTick>& ticks, const AxisRoom& room) {
  bool all = true;
  double end = -std::numeric_limits<double>::infinity();  // where the last label kept ends
  for (AxisTick& t : ticks) {
    if (t.label.empty()) continue;
    const double e = room.extent(t.label);
    t.label_from = std::clamp(t.at - 0.5 * e, -room.overhang_lo, room.length + room.overhang_hi - e);
    if (t.label_from < end + room.gap) {
      t.label.clear();
      all = false;
      continue;
    }
    end = t.label_from + e;
  }
  return all;
}

namespace {

// Ticks at `values`, each labelled by `label`, placed on a linear or log axis.
std::vector<AxisTick> at_values(const std::vector<double>& values, double lo, double hi, bool log, double length,
                                const std::function<std::string(double)>& label) {
  std::vector<AxisTick> t;
  const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
  for (double v : values) {
    const double x = log ? std::log10(v) : v;
    t.push_back({v, (x - a) / (b - a) * length, label(v), 0.0});
  }
  return t;
}

int labelled(const std::vector<AxisTick>& t) {
  return static_cast<int>(std::count_if(t.begin(), t.end(), [](const AxisTick& k) { return !k.label.empty(); }));
}

// As many multiples of a nice step as fit with their labels (5 steps down to 2),
// at least two labelled; else the steps that keep the most labels; whole: a step
// of at least 1.
std::vector<AxisTick> linear_fit(double lo, double hi, bool log, bool whole, const AxisRoom& room) {
  std::vector<AxisTick> best;
  for (int target = 5; target >= 2; --target) {
    const double step = std::max(tick_step(hi - lo, target), whole ? 1.0 : 0.0);
    std::vector<double> v;
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) v.push_back(k * step);
    if (log) std::erase_if(v, [](double x) { return !(x > 0); });
    std::vector<AxisTick> t = at_values(v, lo, hi, log, room.length, [&](double x) { return tick_label(x, step); });
    const bool fits = place_labels(t, room);
    if (fits && labelled(t) >= 2) return t;
    if (best.empty() || labelled(t) > labelled(best)) best = std::move(t);
  }
  return best;
}

}  // namespace

std::vector<AxisTick> axis_ticks(double lo, double hi, bool log, const AxisRoom& room, bool whole) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || (log && !(lo > 0))) return {};
  if (!log) return linear_fit(lo, hi, false, whole, room);
  std::vector<double> decades, fine;
  for (int e = static_cast<int>(std::floor(std::log10(lo))); e <= static_cast<int>(std::ceil(std::log10(hi))); ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      if (!(v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9))) continue;
      fine.push_back(v);
      if (m == 1.0) decades.push_back(v);
    }
  // 1, 2 and 5 times each decade, when every label fits.
  std::vector<AxisTick> t = at_values(fine, lo, hi, true, room.length, log_tick_label);
  if (place_labels(t, room) && labelled(t) >= 2) return t;
  // Every decade ticked, every k-th labelled from the lowest, so the labels stay regular.
  if (decades.size() >= 2) {
    for (std::size_t k = 1;; ++k) {
      std::vector<AxisTick> d = at_values(decades, lo, hi, true, room.length, [](double) { return std::string(); });
      for (std::size_t i = 0; i < d.size(); i += k) d[i].label = log_tick_label(d[i].value);
      if (place_labels(d, room) || k >= d.size()) return d;
    }
  }
  // Less than two decades' ticks: 1, 2 and 5 times them with the labels that fit,
  // or linear ones (with the decade, if any, ticked) where those keep more labels.
  std::vector<AxisTick> lin = linear_fit(lo, hi, true, false, room);
  if (labelled(t) >= 2 && labelled(t) >= labelled(lin)) return t;
  for (double v : decades)
    if (std::none_of(lin.begin(), lin.end(), [&](const AxisTick& k) { return std::abs(k.value / v - 1) < 1e-9; })) {
      AxisTick d = at_values({v}, lo, hi, true, room.length, [](double) { return std::string(); }).front();
      lin.insert(std::lower_bound(lin.begin(), lin.end(), d,
                                  [](const AxisTick& a, const AxisTick& b) { return a.value < b.value; }),
                 d);
    }
  return lin;
}

}  // namespace granular::render
