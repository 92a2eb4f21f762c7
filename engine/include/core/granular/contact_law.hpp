// The normal contact law (docs/physics.md, "The contact force") and the closed
// forms of a binary collision under it (docs/physics.md, "An isolated collision").
//
//   F_ij = [k_n delta - gamma_n m_ij v_n] n,   delta = R_i + R_j - r_ij > 0,
//   n = (x_i - x_j) / r_ij,  v_n = (v_i - v_j) . n,  m_ij = m_i m_j / (m_i + m_j).
//
// This is LAMMPS pair_style gran/hooke k_n 0 gamma_n 0 0 0.
#pragma once

#include <cmath>

namespace granular {

// The seed's "harmonic mass" m_ij (its code's red_mass).
inline double reduced_mass(double m_i, double m_j) { return m_i * m_j / (m_i + m_j); }

// The force magnitude along n (positive = repulsive): the one formula of the
// model. The force kernel (forces.cpp) inlines it specialised at compile time, a
// scene without a dashpot or clamp paying for neither; everything else goes
// through ContactLaw::normal_force.
template <bool Damped, bool Clamp>
inline double normal_force(double k_n, double gamma_n, double overlap, double v_n, double m_ij) {
  double f = k_n * overlap;
  if constexpr (Damped) f -= gamma_n * m_ij * v_n;
  if constexpr (Clamp) f = f < 0.0 ? 0.0 : f;
  return f;
}

struct ContactLaw {
  double k_n = 1.0;
  double gamma_n = 0.0;
  bool non_attractive = false;

  double reduced_mass(double m_i, double m_j) const { return granular::reduced_mass(m_i, m_j); }

  // Force magnitude along n (positive = repulsive) for overlap and normal velocity.
  double normal_force(double overlap, double v_n, double m_ij) const {
    return non_attractive ? granular::normal_force<true, true>(k_n, gamma_n, overlap, v_n, m_ij)
                          : granular::normal_force<true, false>(k_n, gamma_n, overlap, v_n, m_ij);
  }
};

// Closed forms for an isolated pair of reduced mass m_ij (docs/physics.md, "An isolated collision").
struct CollisionClosedForm {
  double omega0 = 0;  // sqrt(k / m_ij)
  double beta = 0;    // gamma / 2
  bool overdamped = false;
  double t_col = 0;          // duration, contact ending at delta = 0 (no clamp)
  double restitution = 0;    // e_n without clamp (0 when overdamped: never separates)
  double t_clamped = 0;      // duration, contact ending when the force reaches 0
  double restitution_clamped = 0;
};

inline CollisionClosedForm collision_closed_form(double k_n, double gamma_n, double m_ij) {
  CollisionClosedForm c;
  c.omega0 = std::sqrt(k_n / m_ij);
  c.beta = 0.5 * gamma_n;
  c.overdamped = c.beta >= c.omega0;
  if (!c.overdamped) {
    const double w = std::sqrt(c.omega0 * c.omega0 - c.beta * c.beta);
    const double pi = std::acos(-1.0);
    c.t_col = pi / w;  // docs/physics.md, An isolated collision
    c.restitution = std::exp(-c.beta * c.t_col);  // the same
    c.t_clamped = (pi - 2.0 * std::atan(c.beta / w)) / w;
    c.restitution_clamped = std::exp(-c.beta * c.t_clamped);
  } else {
    const double big_omega = std::sqrt(c.beta * c.beta - c.omega0 * c.omega0);
    c.t_col = INFINITY;
    c.restitution = 0.0;
    if (big_omega > 0) {
      // Force zero crossing of delta = (v0/Omega) e^(-beta t) sinh(Omega t):
      // tanh(Omega t) = 2 beta Omega / (beta^2 + Omega^2), i.e. Omega t = 2 atanh(Omega/beta).
      c.t_clamped = std::log((c.beta + big_omega) / (c.beta - big_omega)) / big_omega;
      c.restitution_clamped =
          std::exp(-(c.beta / big_omega) * std::log((c.beta + big_omega) / (c.beta - big_omega)));
    } else {
      c.t_clamped = 2.0 / c.beta;  // critical damping: the limit Omega -> 0 of the above
      c.restitution_clamped = std::exp(-2.0);
    }
  }
  return c;
}

// The collision time that time steps are measured against: the seed's t_col
// (eq. 1.7) for an underdamped pair, the undamped pi / omega0 for an overdamped one
// (which never ends on its own), so it stays finite for every gamma.
inline double collision_time(double k_n, double gamma_n, double m_ij) {
  const CollisionClosedForm c = collision_closed_form(k_n, gamma_n, m_ij);
  return c.overdamped ? std::acos(-1.0) / c.omega0 : c.t_col;
}

}  // namespace granular
