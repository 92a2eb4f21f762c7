#include "granular/rest.hpp"

#include <fmt/format.h>

#include "granular/measurement.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace granular {

RestCertificate certify_rest(const State& s, const Box& box, const std::vector<Contact>& contacts,
                             const Rattlers& rattlers, double k_n, double mean_kinetic_energy,
                             const RestTolerance& tolerance) {
  RestCertificate c;
  c.mean_kinetic_energy = mean_kinetic_energy;
  const int n = s.n_free;
  c.backbone = n - rattlers.count;
  const bool backbone = c.backbone > 0;
  auto on_backbone = [&](int i) { return i >= n || !rattlers.is_rattler[static_cast<std::size_t>(i)]; };

  // Net spring force per free grain, the wall loads, and the force scale.
  std::vector<double> fx(static_cast<std::size_t>(n), 0.0), fy(static_cast<std::size_t>(n), 0.0);
  double force_sum = 0.0;
  long long counted = 0;
  for (const Contact& ct : contacts) {
    const double f = k_n * ct.overlap;
    fx[ct.i] += f * ct.nx;
    fy[ct.i] += f * ct.ny;
    if (ct.j < n) {
      fx[ct.j] -= f * ct.nx;
      fy[ct.j] -= f * ct.ny;
    } else if (s.kind[ct.j] == GrainKind::Top) {
      c.load_top -= f * ct.ny;  // n points from the wall particle to the grain: down, ny < 0
    } else {
      c.load_bottom += f * ct.ny;
    }
    const bool kept = on_backbone(ct.i) && on_backbone(ct.j);
    if (!backbone || kept) force_sum += f, ++counted;
  }
  c.backbone_contacts = rattlers.backbone_contacts;
  c.mean_contact_force = counted > 0 ? force_sum / static_cast<double>(counted) : 0.0;

  // Force balance over the backbone (every free grain when there is none).
  double max2 = 0.0, sum2 = 0.0;
  int checked = 0;
  for (int i = 0; i < n; ++i) {
    if (backbone && rattlers.is_rattler[static_cast<std::size_t>(i)]) continue;
    const double f2 = fx[i] * fx[i] + fy[i] * fy[i];
    max2 = std::max(max2, f2);
    sum2 += f2;
    ++checked;
  }
  c.force_scale = std::max(c.mean_contact_force, tolerance.floor);
  if (c.force_scale > 0.0 && checked > 0) {
    c.force_balance_max = std::sqrt(max2) / c.force_scale;
    c.force_balance_rms = std::sqrt(sum2 / checked) / c.force_scale;
  }

  if (!box.periodic_y) {
    // Against the floor too: a rattler resting on one wall with a force of
    // round-off size is no mismatch of the packing's load.
    const double mean = std::max(0.5 * (c.load_top + c.load_bottom), tolerance.floor);
    const double diff = std::fabs(c.load_top - c.load_bottom);
    c.wall_pressure_mismatch = mean > 0.0 ? diff / mean : (diff > 0.0 ? INFINITY : 0.0);
  }

  if (backbone) {
    c.constraints_needed = box.periodic_y ? 2LL * (c.backbone - 1) + 1 : 2LL * c.backbone;
    c.isostatic_excess = static_cast<double>(c.backbone_contacts - c.constraints_needed);
  }

  c.balanced = c.force_balance_max <= tolerance.force &&
               (box.periodic_y || c.wall_pressure_mismatch <= tolerance.force);
  c.at_rest = c.balanced && mean_kinetic_energy <= tolerance.kinetic;
  return c;
}

std::string rest_summary(const Measurement& m) {
  std::string out = fmt::format("{}: |F|/<f> {:.1e} (rms {:.1e})", m.at_rest ? "at rest" : "NOT at rest",
                                m.force_balance_max, m.force_balance_rms);
  if (std::isfinite(m.wall_pressure_mismatch)) out += fmt::format(", walls {:.1e}", m.wall_pressure_mismatch);
  if (std::isfinite(m.isostatic_excess)) return out + fmt::format(", isostatic excess {:+.0f}", m.isostatic_excess);
  return out + ", no backbone";
}

std::string describe_residual(const RestCertificate& c, const RestTolerance& tolerance) {
  std::string out = fmt::format("max |net force| / <f> = {:.3g} and rms {:.3g} on the {} (protocol.force_tolerance = "
                                "{:.3g})",
                                c.force_balance_max, c.force_balance_rms,
                                c.backbone > 0 ? "backbone" : "free grains (no backbone)", tolerance.force);
  if (std::isfinite(c.wall_pressure_mismatch) || std::isinf(c.wall_pressure_mismatch))
    out += fmt::format(", wall pressures differ by {:.3g} of their mean", c.wall_pressure_mismatch);
  return out + fmt::format(", mean kinetic energy per grain {:.3g} (protocol.relaxation_threshold = {:.3g})",
                           c.mean_kinetic_energy, tolerance.kinetic);
}

}  // namespace granular
