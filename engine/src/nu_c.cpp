#include "granular/nu_c.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numeric>

namespace granular {
namespace {

// Z_rattler_free is 0 with no backbone and >= 3 with one (every grain kept has at
// least 3 contacts); the tolerance only guards round-off.
bool rigid(const Measurement& m) { return m.z_rattler_free >= 3.0 - 1e-9; }

// Enough decimals to show `scale` (0.005 -> 3), at least 3.
int decimals_for(double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) return 4;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(scale) - 1e-9)), 3, 8);
}

std::string format(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

}  // namespace

double row_pressure(const Measurement& m, bool periodic) {
  return periodic ? m.pressure_virial : 0.5 * (m.pressure_top + m.pressure_bottom);
}

NuCEstimate estimate_nu_c(const std::vector<Measurement>& input, const NuCOptions& opt) {
  NuCEstimate r;
  if (input.empty()) {
    r.summary = "nu_c not found: no relaxed state was recorded.";
    return r;
  }
  // The sweep's order is increasing nu; sort anyway (stable) so that any row order works.
  std::vector<Measurement> rows = input;
  std::stable_sort(rows.begin(), rows.end(), [](const Measurement& a, const Measurement& b) { return a.nu < b.nu; });
  const std::size_t n = rows.size();

  // (a) The first state with a rigid backbone, bracketed by the one before.
  std::size_t onset = n;
  for (std::size_t i = 0; i < n; ++i)
    if (rigid(rows[i])) {
      onset = i;
      break;
    }
  if (onset < n) {
    r.z_found = true;
    r.z_above = rows[onset].nu;
    if (onset > 0) {
      r.z_bracketed = true;
      r.z_below = rows[onset - 1].nu;
      r.z_nu_c = 0.5 * (r.z_below + r.z_above);
      r.z_half_width = 0.5 * (r.z_above - r.z_below);
    } else {
      r.z_nu_c = r.z_above;
      r.z_half_width = -1.0;
    }
  }

  // (b) P = a (nu - nu_c) through the first states above the floor, from the onset on.
  std::vector<const Measurement*> fit;
  for (std::size_t i = (onset < n ? onset : 0); i < n && static_cast<int>(fit.size()) < opt.fit_states; ++i)
    if (row_pressure(rows[i], opt.periodic) > opt.pressure_floor) fit.push_back(&rows[i]);
  if (fit.size() >= 2) {
    double mx = 0, my = 0;
    for (const Measurement* m : fit) mx += m->nu, my += row_pressure(*m, opt.periodic);
    mx /= fit.size(), my /= fit.size();
    double sxx = 0, sxy = 0;
    for (const Measurement* m : fit) {
      const double dx = m->nu - mx;
      sxx += dx * dx;
      sxy += dx * (row_pressure(*m, opt.periodic) - my);
    }
    if (sxx > 0 && sxy > 0) {
      r.p_found = true;
      r.p_states = static_cast<int>(fit.size());
      r.p_slope = sxy / sxx;
      r.p_nu_c = mx - my / r.p_slope;
    }
  }

  // Combined, and the sentence.
  const double last_nu = rows.back().nu;
  if (r.z_found && r.z_bracketed) {
    const int d = decimals_for(r.z_half_width);
    r.summary = format("nu_c = %.*f +- %.*f (rattler-free Z onset between nu = %.*f and %.*f)", d, r.z_nu_c, d,
                       r.z_half_width, d, r.z_below, d, r.z_above);
    r.found = true;
    if (r.p_found) {
      r.nu_c = 0.5 * (r.z_nu_c + r.p_nu_c);
      r.uncertainty = std::max(r.z_half_width, 0.5 * std::fabs(r.z_nu_c - r.p_nu_c));
      r.summary += format("; pressure fit over %d states: nu_c = %.*f; combined: nu_c = %.*f +- %.*f", r.p_states,
                          d + 1, r.p_nu_c, d + 1, r.nu_c, d + 1, r.uncertainty);
    } else {
      r.nu_c = r.z_nu_c;
      r.uncertainty = r.z_half_width;
      r.summary += format("; no pressure fit (fewer than 2 states above the onset with P > %g)", opt.pressure_floor);
    }
  } else if (r.z_found) {
    const int d = decimals_for(rows.size() > 1 ? rows[1].nu - rows[0].nu : 0.0);
    r.summary = format("nu_c <= %.*f: the first recorded state (nu = %.*f) already has a rigid backbone, so the "
                       "onset is not bracketed; start the sweep lower (protocol.nu_start)",
                       d, r.z_above, d, r.z_above);
    r.found = true;
    r.nu_c = r.z_above;
    r.uncertainty = -1.0;
    if (r.p_found) {
      r.nu_c = std::min(r.p_nu_c, r.z_above);
      r.summary += format("; pressure fit over %d states: nu_c = %.*f", r.p_states, d + 1, r.p_nu_c);
    }
  } else if (r.p_found) {
    r.found = true;
    r.nu_c = r.p_nu_c;
    r.uncertainty = -1.0;
    r.summary = format("nu_c = %.4f from a pressure fit over %d states, but no state up to nu = %.4f has a rigid "
                       "backbone (Z_rattler_free stays 0); raise protocol.nu_end to see the Z onset",
                       r.p_nu_c, r.p_states, last_nu);
  } else {
    r.summary = format("nu_c not found: no relaxed state up to nu = %.4f has a rigid backbone (Z_rattler_free "
                       "stays 0) and the pressure stays below %g, so the sweep ended below the transition; raise "
                       "protocol.nu_end",
                       last_nu, opt.pressure_floor);
  }
  r.summary += ".";
  return r;
}

}  // namespace granular
