#include "granular/nu_c.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace granular {
namespace {

// Enough decimals to show `scale` (0.005 -> 3), at least 3.
int decimals_for(double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) return 4;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(scale) - 1e-9)), 3, 8);
}


}  // namespace

double row_pressure(const Measurement& m, bool periodic) {
  return periodic ? m.pressure_virial : 0.5 * (m.pressure_top + m.pressure_bottom);
}

bool rigid_backbone(const Measurement& m) {
  return std::isfinite(m.isostatic_excess) && m.isostatic_excess >= 0.0;  // NaN: no backbone
}

NuCEstimate estimate_nu_c(const std::vector<Measurement>& input, const NuCOptions& opt) {
  NuCEstimate r;
  // Only states at rest; the sweep's order is increasing nu, but sort anyway
  // (stable) so that any row order works.
  std::vector<Measurement> rows;
  for (const Measurement& m : input) {
    if (m.direction < 0) continue;  // a decompression branch (unjamming) is not the onset under compression
    if (m.at_rest) rows.push_back(m);
    else ++r.rows_not_at_rest;
  }
  r.rows_at_rest = static_cast<int>(rows.size());
  const std::string left_out =
      r.rows_not_at_rest > 0
          ? fmt::format(" ({} of {} states were not at rest and are left out)", r.rows_not_at_rest,
                        r.rows_not_at_rest + r.rows_at_rest)
          : std::string();
  if (rows.empty()) {
    r.summary = input.empty() ? "nu_c not found: no relaxed state was recorded."
                              : "nu_c not found: none of the " + std::to_string(input.size()) +
                                    " recorded states is at rest (at_rest = 0; protocol.rest = \"kinetic\" records "
                                    "states the force criterion would refuse): use protocol.rest = \"certified\".";
    return r;
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Measurement& a, const Measurement& b) { return a.nu < b.nu; });
  const std::size_t n = rows.size();

  // (a) The first rigid state after the last one that is not.
  std::size_t onset = n;
  for (std::size_t i = n; i-- > 0;) {
    if (!rigid_backbone(rows[i])) break;
    onset = i;
  }
  if (onset < n) {
    r.z_found = true;
    r.z_above = rows[onset].nu;
    r.z_c = rows[onset].z_rattler_free;
    r.excess_at_onset = rows[onset].isostatic_excess;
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
  if (fit.size() < 2) {
    r.p_reason = fmt::format("{} state{} at rest {} have P > {:g}, and a line needs 2", fit.size(),
                             fit.size() == 1 ? "" : "s", onset < n ? "from the onset on" : "in the sweep",
                             opt.pressure_floor);
  } else {
    double mx = 0, my = 0;
    for (const Measurement* m : fit) mx += m->nu, my += row_pressure(*m, opt.periodic);
    mx /= fit.size(), my /= fit.size();
    double sxx = 0, sxy = 0;
    for (const Measurement* m : fit) {
      const double dx = m->nu - mx;
      sxx += dx * dx;
      sxy += dx * (row_pressure(*m, opt.periodic) - my);
    }
    if (!(sxx > 0)) {
      r.p_reason = fmt::format("the {} states above P = {:g} all have nu = {:.4f}", fit.size(), opt.pressure_floor,
                               fit.front()->nu);
    } else if (!(sxy > 0)) {
      r.p_reason = fmt::format("over the {} states from nu = {:.4f} to {:.4f} the pressure does not rise "
                               "with nu (fitted slope {:.3g}), so they are not the jammed branch P = a (nu - nu_c)",
                               fit.size(), fit.front()->nu, fit.back()->nu, sxy / sxx);
    } else {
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
    r.summary = fmt::format("nu_c = {0:.{4}f} +- {1:.{4}f} (isostatic backbone from nu = {2:.{4}f} on, Z_rf = {3:.2f}; "
                            "not at {5:.{4}f})",
                            r.z_nu_c, r.z_half_width, r.z_above, r.z_c, d, r.z_below);
    r.found = true;
    if (r.p_found) {
      r.nu_c = 0.5 * (r.z_nu_c + r.p_nu_c);
      r.uncertainty = std::max(r.z_half_width, 0.5 * std::fabs(r.z_nu_c - r.p_nu_c));
      r.summary += fmt::format("; pressure fit over {} states: nu_c = {:.{}f}; combined: nu_c = {:.{}f} +- {:.{}f}",
                               r.p_states, r.p_nu_c, d + 1, r.nu_c, d + 1, r.uncertainty, d + 1);
    } else {
      r.nu_c = r.z_nu_c;
      r.uncertainty = r.z_half_width;
      r.summary += "; no pressure fit: " + r.p_reason;
    }
  } else if (r.z_found) {
    const int d = decimals_for(rows.size() > 1 ? rows[1].nu - rows[0].nu : 0.0);
    r.summary = fmt::format("nu_c <= {0:.{1}f}: the first state at rest (nu = {0:.{1}f}) already has an isostatic "
                            "backbone, so the onset is not bracketed; start the sweep lower (protocol.nu_start)",
                            r.z_above, d);
    r.found = true;
    r.nu_c = r.z_above;
    r.uncertainty = -1.0;
    if (r.p_found) {
      r.nu_c = std::min(r.p_nu_c, r.z_above);
      r.summary += fmt::format("; pressure fit over {} states: nu_c = {:.{}f}", r.p_states, r.p_nu_c, d + 1);
    }
  } else if (r.p_found) {
    r.found = true;
    r.nu_c = r.p_nu_c;
    r.uncertainty = -1.0;
    r.summary = fmt::format("nu_c = {:.4f} from a pressure fit over {} states, but the last state at rest (nu = {:.4f}) "
                            "has no isostatic backbone; raise protocol.nu_end to see the onset",
                            r.p_nu_c, r.p_states, last_nu);
  } else {
    r.summary = fmt::format("nu_c not found: the last state at rest (nu = {:.4f}) has no isostatic backbone and {}, so "
                            "the sweep ended below the transition; raise protocol.nu_end",
                            last_nu, r.p_reason);
  }
  r.summary += left_out + ".";
  return r;
}

}  // namespace granular
