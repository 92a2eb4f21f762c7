#include "granular/stability.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "granular/contact_law.hpp"

namespace granular {

namespace {
double dashpot_limit(DampingVelocity damping) {
  return damping == DampingVelocity::Predicted ? kDashpotLimitPredicted : kDashpotLimitHalfStep;
}
}  // namespace

// (dt / dt_s)^2 + gamma_n dt / g = 1 solved for dt > 0 (scene_builder.hpp), in
// the form that does not cancel: dt = 2 / (b + sqrt(b^2 + 4 a)), a = 1 / dt_s^2,
// b = gamma_n / g.
double stability_bound(double k_n, double gamma_n, double m_ij_min, DampingVelocity damping) {
  const double dt_s = kSpringFraction * 2.0 * std::sqrt(m_ij_min / k_n);
  const double a = 1.0 / (dt_s * dt_s), b = std::max(gamma_n, 0.0) / dashpot_limit(damping);
  return 2.0 / (b + std::hypot(b, 2.0 * std::sqrt(a)));  // hypot: no overflow for a huge gamma_n
}

double stability_gamma_bound(double k_n, double dt, double m_ij_min, DampingVelocity damping) {
  const double dt_s = kSpringFraction * 2.0 * std::sqrt(m_ij_min / k_n);
  const double r = dt / dt_s;
  return r < 1.0 ? dashpot_limit(damping) * (1.0 - r * r) / dt : 0.0;
}

StabilityInfo stability_info(double m_ij_min, double m_ij_max, double k_n, double gamma_n, double dt,
                             DampingVelocity damping) {
  StabilityInfo st;
  st.m_ij_min = m_ij_min;
  st.m_ij_max = m_ij_max;
  st.t_col_smallest = collision_time(k_n, gamma_n, m_ij_min);
  st.t_col_heaviest = collision_time(k_n, gamma_n, m_ij_max);
  st.dt = dt;
  st.pair_bound = 2.0 * std::sqrt(m_ij_min / k_n);
  st.dt_max = stability_bound(k_n, gamma_n, m_ij_min, damping);
  st.gamma_max = stability_gamma_bound(k_n, dt, m_ij_min, damping);
  return st;
}

std::string stability_problem(const StabilityInfo& st, double gamma_n, DampingVelocity damping) {
  if (st.dt < st.dt_max) return "";
  // A dashpot so strong that the bound is a vanishing fraction of the spring's:
  // the time step is not what to change, gamma_n is.
  if (gamma_n > 0.0 && !(st.dt_max > 1e-3 * st.pair_bound)) {
    // The gamma_n that the default dt (0.02 of the undamped collision time, pi
    // sqrt(m_ij/k_n)) allows; k_n from the pair bound 2 sqrt(m_ij/k_n).
    const double k_n = 4.0 * st.m_ij_min / (st.pair_bound * st.pair_bound);
    const double dt_default = 0.02 * std::acos(-1.0) * 0.5 * st.pair_bound;
    const double gamma_at_default = stability_gamma_bound(k_n, dt_default, st.m_ij_min, damping);
    return fmt::format(
        "contact.gamma_n = {:.6g} leaves no usable time step: with it the stability bound is dt < {:.3g}, {:.2g} of "
        "the undamped smallest pair's 2 sqrt(m_ij/k_n) = {:.6g} (the dashpot alone needs gamma_n dt below a fixed "
        "fraction of the reduced mass). Use contact.gamma_n <= {:.4g}, which allows the default time step (the seed "
        "uses 1 and 1.5).",
        gamma_n, st.dt_max, st.dt_max / st.pair_bound, st.pair_bound, 0.999 * gamma_at_default);
  }
  std::string out = fmt::format(
      "time.dt = {:.6g} cannot be stable: with contact.gamma_n = {:.6g} and time.damping_velocity = \"{}\", "
      "the stability bound is dt < {:.6g}. It comes from the smallest pair (reduced mass {:.6g}; one isolated pair "
      "needs dt < 2 sqrt(m_ij/k_n) = {:.6g}) with a margin below where dense packings were measured to break "
      "(bench_stability; README, Stability): use time.dt <= {:.4g} (time.dt_fraction <= {:.3g}{})",
      st.dt, gamma_n, to_string(damping), st.dt_max, st.m_ij_min, st.pair_bound, 0.999 * st.dt_max,
      0.999 * st.dt_max / st.t_col_smallest,
      0.02 * st.t_col_smallest < st.dt_max ? "; the default 0.02 resolves collisions well" : "");
  if (st.gamma_max > 0.0 && gamma_n > st.gamma_max)
    out += fmt::format(", or contact.gamma_n <= {:.4g} at this dt", 0.999 * st.gamma_max);
  return out + ".";
}

}  // namespace granular
