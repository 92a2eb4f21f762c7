#include "granular/power_law.hpp"

#include <algorithm>
#include <random>

namespace granular {

PowerFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y) {
  PowerFit f;
  const std::size_t n = std::min(x.size(), y.size());
  std::vector<double> lx, ly;
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isfinite(x[k]) && std::isfinite(y[k]) && x[k] > 0.0 && y[k] > 0.0) {
      lx.push_back(std::log(x[k]));
      ly.push_back(std::log(y[k]));
    } else {
      ++f.left_out;
    }
  }
  f.points = static_cast<int>(lx.size());
  if (lx.size() < 2) {
    f.reason = "fewer than 2 points above zero (" + std::to_string(f.points) + ")";
    return f;
  }
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) mx += lx[k], my += ly[k];
  mx /= static_cast<double>(lx.size()), my /= static_cast<double>(lx.size());
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) sxx += (lx[k] - mx) * (lx[k] - mx), sxy += (lx[k] - mx) * (ly[k] - my);
  if (!(sxx > 0.0)) {
    f.reason = "every point at the same x";
    return f;
  }
  f.exponent = sxy / sxx;
  f.prefactor = std::exp(my - f.exponent * mx);
  if (lx.size() > 2) {
    double ss = 0;
    for (std::size_t k = 0; k < lx.size(); ++k) {
      const double r = ly[k] - (my + f.exponent * (lx[k] - mx));
      ss += r * r;
    }
    f.exponent_stderr = std::sqrt(ss / static_cast<double>(lx.size() - 2) / sxx);
  }
  f.ok = true;
  return f;
}

namespace {

PowerFit fit_members(const std::vector<PowerSeries>& members, const std::vector<std::size_t>& pick) {
  std::vector<double> x, y;
  for (std::size_t k : pick) {
    x.insert(x.end(), members[k].x.begin(), members[k].x.end());
    y.insert(y.end(), members[k].y.begin(), members[k].y.end());
  }
  return fit_power_law(x, y);
}

PowerSeries means_of(const std::vector<PowerSeries>& members, const std::vector<std::size_t>& pick) {
  PowerSeries m;
  if (members.empty()) return m;
  m.x = members.front().x;
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t k : pick)
      if (i < members[k].y.size() && std::isfinite(members[k].y[i])) sum += members[k].y[i], ++n;
    m.y.push_back(n > 0 ? sum / n : NAN);
  }
  return m;
}

PowerFit fit_of_means(const std::vector<PowerSeries>& members, const std::vector<std::size_t>& pick) {
  const PowerSeries m = means_of(members, pick);
  return fit_power_law(m.x, m.y);
}

}  // namespace

// The fit of every member, and its spread over resamples of the members.
PooledFit fit_bootstrapped(std::size_t members, const std::function<PowerFit(const std::vector<std::size_t>&)>& fit,
                           int resamples, std::uint64_t rng_seed) {
  PooledFit p;
  std::vector<std::size_t> all(members);
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  p.fit = fit(all);
  if (!p.fit.ok || members < 2) return p;
  std::mt19937_64 rng(rng_seed);
  std::uniform_int_distribution<std::size_t> draw(0, members - 1);
  std::vector<double> e;
  std::vector<std::size_t> pick(members);
  for (int r = 0; r < resamples; ++r) {
    for (std::size_t& k : pick) k = draw(rng);
    const PowerFit f = fit(pick);
    if (f.ok) e.push_back(f.exponent);
  }
  p.resamples = static_cast<int>(e.size());
  if (e.size() >= 2) {
    double m = 0;
    for (double v : e) m += v;
    m /= static_cast<double>(e.size());
    double ss = 0;
    for (double v : e) ss += (v - m) * (v - m);
    p.exponent_err = std::sqrt(ss / static_cast<double>(e.size() - 1));
  }
  return p;
}

PooledFit fit_pooled(const std::vector<PowerSeries>& members, int resamples, std::uint64_t rng_seed) {
  return fit_bootstrapped(
      members.size(), [&](const std::vector<std::size_t>& pick) { return fit_members(members, pick); }, resamples,
      rng_seed);
}

PooledFit fit_means(const std::vector<PowerSeries>& members, int resamples, std::uint64_t rng_seed) {
  return fit_bootstrapped(
      members.size(), [&](const std::vector<std::size_t>& pick) { return fit_of_means(members, pick); }, resamples,
      rng_seed);
}

PowerSeries member_means(const std::vector<PowerSeries>& members) {
  std::vector<std::size_t> all(members.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  return means_of(members, all);
}

}  // namespace granular
