// The energy ledger over a seed sweep (gamma = 1): the walls' work goes into the
// packing and out through the dashpots, and the residual
//   E_k + E_p - (E_0 + W_ext - D)
// is the integrator's energy error (docs/physics.md, What is measured). It must stay small
// relative to the work done, with a bound set by the scheme's order:
//
//  - Half step: the dashpot sees a velocity dt/2 old, so each contact's dissipated
//    energy is off by a fraction O(beta dt), beta = gamma / 2; all the work done
//    passes through the contacts, so |residual| <= beta dt W_ext.
//  - Predicted and Corrected: second order; velocity Verlet's energy error for a
//    contact is at most (omega dt)^2 / 4 of its energy (its shadow energy), and the
//    dashpot's trapezoidal sum is also O(dt^2): |residual| <= (omega dt)^2 / 2 W_ext,
//    omega = pi / t_col of the stiffest pair, the largest frequency in the scene.
//
// Measured (seed preset, dt = t_col/50): worst |residual| / W_ext over the rows
// 3.7e-3 half step (bound 1.3e-2), 4.4e-4 predicted and 2.4e-4 corrected (bound
// 2.0e-3); halving dt divides the final residual by 1.8 (half step) and by 4.2
// and 4.4 (predicted, corrected).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "granular/experiment.hpp"
#include "granular/presets.hpp"

namespace {

using granular::Experiment;
using granular::Measurement;

constexpr double kPi = 3.14159265358979323846;

struct Sweep {
  double dt = 0.0, t_col = 0.0, gamma = 0.0, initial = 0.0;
  double worst_ratio = 0.0;  // max over rows of |residual| / W_ext
  double final_ratio = 0.0;
  std::vector<Measurement> rows;
};

Sweep run(const std::string& scheme, const std::string& dt_fraction = "0.02") {
  Experiment e(granular::load_preset(
      "seed", {"time.damping_velocity=\"" + scheme + "\"", "time.dt_fraction=" + dt_fraction}));
  while (!e.done()) e.advance(100000);
  Sweep s;
  s.dt = e.world().settings().dt;
  s.t_col = e.stability().t_col_smallest;
  s.gamma = e.world().settings().law.gamma_n;
  s.rows = e.rows();
  s.initial = e.world().ledger().initial;
  for (const Measurement& m : s.rows) s.worst_ratio = std::max(s.worst_ratio, std::abs(m.ledger_residual) / m.external_work);
  s.final_ratio = std::abs(s.rows.back().ledger_residual) / s.rows.back().external_work;
  // The ledger's own bookkeeping: what the kernel summed is what measure() finds.
  const Measurement now = granular::measure(e.world(), 2.0);
  EXPECT_NEAR(now.potential, e.world().ledger().potential, 1e-12 * (1.0 + now.potential));
  EXPECT_NEAR(now.kinetic, e.world().ledger().kinetic, 1e-15);
  return s;
}

void check_rows(const Sweep& s, double bound_fraction, const char* scheme) {
  ASSERT_EQ(s.rows.size(), 16u);
  double w_prev = 0.0, d_prev = 0.0;
  for (const Measurement& m : s.rows) {
    SCOPED_TRACE(std::string(scheme) + " nu " + std::to_string(m.nu));
    EXPECT_GT(m.external_work, 0.0);
    EXPECT_LE(std::abs(m.ledger_residual), bound_fraction * m.external_work);
    // Compression only adds energy, dashpots only take it.
    EXPECT_GE(m.external_work, w_prev);
    EXPECT_GE(m.dissipated, d_prev);
    w_prev = m.external_work, d_prev = m.dissipated;
    // The row's energies are the ledger's: E_k + E_p = E_0 + W - D + residual.
    EXPECT_NEAR(m.potential + m.kinetic, s.initial + m.external_work - m.dissipated + m.ledger_residual,
                1e-12 + 1e-9 * m.external_work);
  }
}

TEST(EnergyLedger, HalfStepResidualFirstOrderBound) {
  const Sweep s = run("half-step");
  const double bound = 0.5 * s.gamma * s.dt;  // beta dt
  std::printf("[ledger] half-step: worst |residual|/W_ext %.3e, final %.3e (bound beta dt = %.3e)\n", s.worst_ratio,
              s.final_ratio, bound);
  check_rows(s, bound, "half-step");
}

TEST(EnergyLedger, SecondOrderSchemesResidualBound) {
  for (const char* scheme : {"predicted", "corrected"}) {
    const Sweep s = run(scheme);
    const double omega_dt = kPi / s.t_col * s.dt;
    const double bound = 0.5 * omega_dt * omega_dt;
    std::printf("[ledger] %s: worst |residual|/W_ext %.3e, final %.3e (bound (omega dt)^2 / 2 = %.3e)\n", scheme,
                s.worst_ratio, s.final_ratio, bound);
    check_rows(s, bound, scheme);
  }
}

// Corrected beats the half step at the same dt; halving dt halves the half
// step's residual and quarters the corrected one's (the sweeps' trajectories
// differ, chaotically, so the ratios are allowed some slack: > 1.4 and > 2.8).
TEST(EnergyLedger, CorrectedBeatsHalfStepAndOrders) {
  const Sweep half = run("half-step"), half_fine = run("half-step", "0.01");
  const Sweep corr = run("corrected"), corr_fine = run("corrected", "0.01");
  std::printf("[ledger] final |residual|/W_ext: half-step %.3e (dt/2: %.3e, ratio %.2f), corrected %.3e (dt/2: "
              "%.3e, ratio %.2f)\n",
              half.final_ratio, half_fine.final_ratio, half.final_ratio / half_fine.final_ratio, corr.final_ratio,
              corr_fine.final_ratio, corr.final_ratio / corr_fine.final_ratio);
  EXPECT_LT(corr.final_ratio, half.final_ratio / 4.0);
  EXPECT_LT(corr.worst_ratio, half.worst_ratio / 4.0);
  EXPECT_LT(corr_fine.final_ratio, half_fine.final_ratio / 4.0);
  EXPECT_GT(half.final_ratio / half_fine.final_ratio, 1.4);
  EXPECT_LT(half.final_ratio / half_fine.final_ratio, 2.8);
  EXPECT_GT(corr.final_ratio / corr_fine.final_ratio, 2.8);
}

}  // namespace
