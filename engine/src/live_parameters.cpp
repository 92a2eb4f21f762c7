#include "granular/live_parameters.hpp"

#include <algorithm>
#include <cmath>

#include "granular/contact_law.hpp"

namespace granular {
namespace {

void fixed(double lo, double hi, double& a, double& b) { a = lo, b = hi; }

}  // namespace

const std::vector<LiveParameter>& live_parameters() {
  static const std::vector<LiveParameter> table = {
      {"contact.gamma_n", "gamma_n (damping)", "1/t0",
       "Dashpot strength: how much of a collision's energy each contact takes.", LiveKind::Log, true,
       [](const Settings& s) { return s.contact.gamma_n; }, [](Settings& s, double v) { s.contact.gamma_n = v; },
       [](const LiveContext& c, double& lo, double& hi) {
         // Up to the damping the running step stays stable with (stability.hpp).
         const double max = stability_gamma_bound(c.settings.contact.k_n, c.dt, c.stability.m_ij_min,
                                                  c.settings.time.damping_velocity);
         lo = 1e-3, hi = std::max(1e-3, 0.999 * max);
       }},
      {"contact.non_attractive", "non-attractive clamp", "",
       "Stops the dashpot pulling two separating grains together at the end of a contact.", LiveKind::Toggle,
       true, [](const Settings& s) { return s.contact.non_attractive ? 1.0 : 0.0; },
       [](Settings& s, double v) { s.contact.non_attractive = v != 0.0; },
       [](const LiveContext&, double& lo, double& hi) { fixed(0, 1, lo, hi); }},
      {"time.dt", "dt (time step)", "t0", "Velocity Verlet's step; below the stability bound of the smallest pair.",
       LiveKind::Log, true, [](const Settings& s) { return s.time.dt; }, [](Settings& s, double v) { s.time.dt = v; },
       [](const LiveContext& c, double& lo, double& hi) {
         const double bound = stability_bound(c.settings.contact.k_n, c.settings.contact.gamma_n,
                                              c.stability.m_ij_min, c.settings.time.damping_velocity);
         lo = 1e-3 * bound, hi = 0.999 * bound;
       }},
      {"protocol.step", "compression step", "nu",
       "How far each compression goes before the packing relaxes again.", LiveKind::Log, false,
       [](const Settings& s) { return s.protocol.step; }, [](Settings& s, double v) { s.protocol.step = v; },
       [](const LiveContext& c, double& lo, double& hi) {
         if (c.settings.protocol.step_unit == StepUnit::PackingFraction) fixed(1e-4, 0.05, lo, hi);
         else fixed(1e-4, 0.5, lo, hi);
       }},
      {"protocol.relaxation_threshold", "relaxation threshold", "k_n x0^2",
       "Mean kinetic energy per grain below which a state may count as relaxed.", LiveKind::Log, false,
       [](const Settings& s) { return s.protocol.relaxation_threshold; },
       [](Settings& s, double v) { s.protocol.relaxation_threshold = v; },
       [](const LiveContext&, double& lo, double& hi) { fixed(1e-14, 1e-2, lo, hi); }},
      {"protocol.force_tolerance", "force tolerance", "<f>",
       "Largest net force on a backbone grain, over the mean contact force, that still counts as rest.",
       LiveKind::Log, false, [](const Settings& s) { return s.protocol.force_tolerance; },
       [](Settings& s, double v) { s.protocol.force_tolerance = v; },
       [](const LiveContext&, double& lo, double& hi) { fixed(1e-6, 1.0, lo, hi); }},
  };
  return table;
}

const LiveParameter* find_live_parameter(std::string_view key) {
  for (const LiveParameter& p : live_parameters())
    if (key == p.key) return &p;
  return nullptr;
}

std::vector<LiveValue> live_values(const LiveContext& context) {
  std::vector<LiveValue> out;
  for (const LiveParameter& p : live_parameters()) {
    LiveValue v;
    v.parameter = &p;
    v.value = p.get(context.settings);
    if (std::string_view(p.key) == "time.dt" && v.value == 0.0) v.value = context.dt;  // derived from dt_fraction
    p.range(context, v.lo, v.hi);
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> validate_running(const Settings& s, const StabilityInfo& stability) {
  std::vector<std::string> problems = s.validate();
  if (!problems.empty()) return problems;
  const double t_col = collision_time(s.contact.k_n, s.contact.gamma_n, stability.m_ij_min);
  const double dt = s.time.dt > 0.0 ? s.time.dt : s.time.dt_fraction * t_col;
  const StabilityInfo now = stability_info(stability.m_ij_min, stability.m_ij_max, s.contact.k_n, s.contact.gamma_n,
                                           dt, s.time.damping_velocity);
  if (std::string why = stability_problem(now, s.contact.gamma_n, s.time.damping_velocity); !why.empty())
    problems.push_back(std::move(why));
  return problems;
}

}  // namespace granular
