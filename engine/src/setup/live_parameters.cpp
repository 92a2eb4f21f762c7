#include "granular/live_parameters.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "granular/contact_law.hpp"
#include "setting_specs.hpp"

namespace granular {

double LiveParameter::get(const Settings& s) const {
  Settings& m = const_cast<Settings&>(s);  // the accessors only read here
  return toggle ? (toggle(m) ? 1.0 : 0.0) : number(m);
}

void LiveParameter::set(Settings& s, double v) const {
  if (toggle) toggle(s) = v != 0.0;
  else number(s) = v;
}

// Every setting whose spec is live, in the scene file's order.
const std::vector<LiveParameter>& live_parameters() {
  static const std::vector<LiveParameter> table = [] {
    std::vector<LiveParameter> out;
    for (const spec::SettingSpec& k : spec::table()) {
      if (!k.is_live) continue;
      LiveParameter p{k.key, k.live.label, k.unit, k.help, k.live.kind, k.live.world, k.live.range, k.live.shown};
      p.number = k.real;
      p.toggle = k.flag;
      out.push_back(p);
    }
    return out;
  }();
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
    v.value = p.value(context);
    p.range(context, v.lo, v.hi);
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> validate_running(const Settings& s, const StabilityInfo& stability, std::string_view changed) {
  std::vector<std::string> problems = s.validate();
  if (problems.empty()) {
    const double t_col = collision_time(s.contact.k_n, s.contact.gamma_n, stability.m_ij_min);
    const double dt = s.time.dt > 0.0 ? s.time.dt : s.time.dt_fraction * t_col;
    const StabilityInfo now = stability_info(stability.m_ij_min, stability.m_ij_max, s.contact.k_n, s.contact.gamma_n,
                                             dt, s.time.damping_velocity);
    std::string why = stability_problem(now, s.contact.gamma_n, s.time.damping_velocity);
    // A dashpot raised past what the running step allows: the bound on gamma_n
    // at this dt, not the dt bound for the new gamma_n (#30 item 14: gamma_n =
    // 100 was refused in six lines that began with time.dt).
    if (changed == "contact.gamma_n" && !why.empty() && why.starts_with("time.dt") && now.gamma_max > 0.0)
      why = fmt::format("contact.gamma_n = {:.6g} is too strong a dashpot for the running time.dt = {:.4g}: at this "
                        "step use contact.gamma_n <= {:.4g} (the seed uses 1 and 1.5), or lower time.dt first.",
                        s.contact.gamma_n, dt, 0.999 * now.gamma_max);
    if (!why.empty()) problems.push_back(std::move(why));
  }
  if (problems.empty() || changed.empty()) return problems;
  // The key the user changed leads; a problem it caused elsewhere says so first.
  std::stable_partition(problems.begin(), problems.end(), [&](const std::string& p) { return p.starts_with(changed); });
  if (!problems.front().starts_with(changed)) {
    const LiveParameter* p = find_live_parameter(changed);
    problems.front() = p ? fmt::format("{} = {:.6g} refused: {}", changed, p->get(s), problems.front())
                         : fmt::format("{} refused: {}", changed, problems.front());
  }
  return problems;
}

}  // namespace granular
