// The time step a scene may run with: the stability bound, and the collision
// times a step is measured against. Below the scene builder, so that the world,
// the relaxation and the engine thread can ask without reaching up a layer.
#pragma once

#include <string>

#include "granular/settings.hpp"

namespace granular {

struct StabilityInfo {
  double t_col_smallest = 0.0;  // of the pair with the smallest reduced mass
  double t_col_heaviest = 0.0;  // of the heaviest pair (the slowest contact)
  double dt = 0.0;              // the step the scene runs with
  double dt_max = 0.0;          // refused above this (see stability_bound)
  double gamma_max = 0.0;       // largest gamma_n stable with dt (see stability_gamma_bound)
  double pair_bound = 0.0;      // 2 sqrt(m_ij_min / k_n): Verlet's limit for one isolated pair
  double m_ij_min = 0.0, m_ij_max = 0.0;
};

// From the state's pair extremes (reduced_mass_range), the law and the step.
StabilityInfo stability_info(double m_ij_min, double m_ij_max, double k_n, double gamma_n, double dt,
                             DampingVelocity damping);

// "" when st.dt is below the bound, else the refusal naming time.dt, the bound, the
// smallest pair and the dt (and gamma_n) to use: the one text scene validation
// and live changes give.
std::string stability_problem(const StabilityInfo& st, double gamma_n, DampingVelocity damping);

// The largest time step scene validation accepts (a scene is refused at or above
// it), measured, with a margin, rather than taken from one pair.
//
// Velocity Verlet is stable for an isolated pair while omega0 dt < 2, i.e.
// dt < 2 sqrt(m_ij/k_n) (the "pair bound"). A dense packing is stiffer: a small
// grain pressed by several neighbours has modes above omega0. bench_stability
// pushes dt, gamma_n, wall jumps and unrelaxed strain on relaxed states of the
// seed and teaching presets below, near and above nu_c, 4000-step trials, and
// finds (units of the pair bound 2 sqrt(m_ij,min/k_n) of each scene's smallest
// pair):
//   gamma_n = 0:   breaks above 0.61 to 0.80 (the Hessians of the states at
//                  and above nu_c give 2/omega_max = 0.79 to 0.94; undamped, a
//                  coarse dt heats the packing slowly, which ends some trials
//                  first)
//   dashpot alone: gamma_n dt < 0.72 (half-step, corrected), 0.36 (predicted): a
//                  grain with several contacts is damped several times faster
//                  than one pair, and an explicit dashpot overshoots
//   both (gamma_n = 1): 0.55 to 1.1 (half-step), 0.39 to 0.97 (predicted),
//                  0.65 to 1.4 (corrected); the single-mode form of
//                  omega^2 dt^2 + 2 c dt < 4, (dt / dt_s)^2 + gamma_n dt / g < 1
//                  with dt_s = 0.61 and g as above, lies below every one.
// The bound takes that form with the limits divided by about 1.5 (spring; 2 from
// the Hessians) and 1.8 (dashpot):
//   (dt / (kSpringFraction 2 sqrt(m_ij_min/k_n)))^2 + gamma_n dt / g < 1,
//   kSpringFraction = 0.4, g = kDashpotLimitHalfStep = 0.4 (half-step, corrected)
//   or kDashpotLimitPredicted = 0.2 (predicted),
// which is at least 2.0 below every damped measurement. At the bound the
// stiffest modes stay at omega dt < 2 x 0.4 / 0.79 = 1.0, where Verlet's energy
// error is a quarter of the energy of a mode (the run-time guard allows half,
// world.cpp); whole preset sweeps (seed, teaching) finish at it with E never
// rising between wall moves, the seed's nu_c within 0.01 of the default dt's; unrelaxed
// overcompression breaks at the same strain (0.28 to 0.45, grains pushed through
// a wall) as at the presets' dt; 10^7 damped steps under cyclic compression keep
// the ledger residual at 0.6% of the work done. At gamma_n = 0 the bound is
// 0.8 sqrt(m_ij_min / k_n) = 0.25 t_col of the smallest pair, but undamped runs
// that long heat there: build_scene warns above 0.05 x the pair bound.
inline constexpr double kSpringFraction = 0.4;
inline constexpr double kDashpotLimitHalfStep = 0.4;
inline constexpr double kDashpotLimitPredicted = 0.2;
double stability_bound(double k_n, double gamma_n, double m_ij_min,
                       DampingVelocity damping = DampingVelocity::HalfStep);
// The largest gamma_n the same criterion accepts at a given dt (0 when dt itself is
// past the undamped bound).
double stability_gamma_bound(double k_n, double dt, double m_ij_min,
                             DampingVelocity damping = DampingVelocity::HalfStep);

}  // namespace granular
