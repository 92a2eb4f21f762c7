// nu_c from a sweep's rows (nu_c.hpp), on synthetic rows with a known transition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "granular/nu_c.hpp"

using namespace granular;

namespace {

constexpr double kNuC = 0.8431;  // the synthetic sweep's transition
constexpr double kSlope = 0.7;   // P = kSlope (nu - kNuC) above it

// A sweep from 0.75 in steps of 0.01 up to nu_end, every state at rest: below
// kNuC every grain is a rattler (no backbone, isostatic_excess NaN) and the
// pressure is round-off noise well below the floor; above it an isostatic-or-better
// backbone with Z_rf > 3 and a pressure linear in nu. `periodic` puts P in the
// virial column and leaves the wall columns at 0.
std::vector<Measurement> synthetic_sweep(double nu_end, bool periodic = false) {
  std::vector<Measurement> rows;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-2e-5, 2e-5);
  for (int k = 0;; ++k) {
    const double nu = 0.75 + 0.01 * k;
    if (nu > nu_end + 1e-9) break;
    Measurement m;
    m.index = k;
    m.grid_index = k;
    m.nu = nu;
    const bool jammed = nu > kNuC;
    m.rattlers = jammed ? 5 : 100;
    m.z = jammed ? 3.8 + 5 * (nu - kNuC) : 0.5;
    m.z_rattler_free = jammed ? 4.0 + 5 * (nu - kNuC) : 0.0;
    m.isostatic_excess = jammed ? std::round(500 * (nu - kNuC)) : NAN;
    m.at_rest = 1;
    const double p = jammed ? kSlope * (nu - kNuC) : noise(rng);
    if (periodic) {
      m.pressure_virial = p;
    } else {
      m.pressure_top = p * 1.02;  // the two walls differ a little; their mean is p
      m.pressure_bottom = p * 0.98;
      m.pressure_virial = noise(rng);  // unused with walls
    }
    rows.push_back(m);
  }
  return rows;
}

TEST(NuC, FindsTheKnownTransitionFromZAndPressure) {
  const NuCEstimate r = estimate_nu_c(synthetic_sweep(0.90));
  ASSERT_TRUE(r.found);
  ASSERT_TRUE(r.z_found);
  ASSERT_TRUE(r.z_bracketed);
  EXPECT_NEAR(r.z_below, 0.84, 1e-12);
  EXPECT_NEAR(r.z_above, 0.85, 1e-12);
  EXPECT_NEAR(r.z_nu_c, 0.845, 1e-12);
  EXPECT_NEAR(r.z_half_width, 0.005, 1e-12);
  EXPECT_LE(r.z_below, kNuC);
  EXPECT_GE(r.z_above, kNuC);
  ASSERT_TRUE(r.p_found);
  EXPECT_EQ(r.p_states, 4);
  EXPECT_NEAR(r.p_nu_c, kNuC, 1e-9);  // exactly linear: the fit recovers it
  EXPECT_NEAR(r.p_slope, kSlope, 1e-9);
  EXPECT_NEAR(r.nu_c, 0.5 * (0.845 + kNuC), 1e-9);
  EXPECT_NEAR(r.uncertainty, 0.005, 1e-12);
  EXPECT_NE(r.summary.find("nu_c = 0.845 +- 0.005"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("isostatic backbone from nu = 0.850 on"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("not at 0.840"), std::string::npos) << r.summary;
  EXPECT_EQ(r.rows_not_at_rest, 0);
  EXPECT_NE(r.summary.find("pressure fit over 4 states: nu_c = 0.8431"), std::string::npos) << r.summary;
}

TEST(NuC, PeriodicBoxUsesTheVirialPressure) {
  NuCOptions opt;
  opt.periodic = true;
  const NuCEstimate r = estimate_nu_c(synthetic_sweep(0.90, true), opt);
  ASSERT_TRUE(r.p_found);
  EXPECT_NEAR(r.p_nu_c, kNuC, 1e-9);
  // With the walls' columns (all 0 here) there is nothing to fit.
  EXPECT_FALSE(estimate_nu_c(synthetic_sweep(0.90, true)).p_found);
}

TEST(NuC, FitUsesOnlyStatesAboveTheFloorFromTheOnset) {
  std::vector<Measurement> rows = synthetic_sweep(0.90);
  // A large residual pressure below the onset must not enter the fit.
  rows[3].pressure_top = rows[3].pressure_bottom = 0.05;
  // Nor a state above the onset that is still below the floor.
  NuCOptions opt;
  opt.pressure_floor = 0.7 * 0.01;  // excludes nu = 0.85 (P = 0.0048)
  const NuCEstimate r = estimate_nu_c(rows, opt);
  ASSERT_TRUE(r.p_found);
  EXPECT_NEAR(r.p_nu_c, kNuC, 1e-9);
  EXPECT_EQ(r.p_states, 4);
  opt.fit_states = 2;
  EXPECT_EQ(estimate_nu_c(rows, opt).p_states, 2);
}

TEST(NuC, RowOrderDoesNotMatter) {
  std::vector<Measurement> rows = synthetic_sweep(0.90);
  std::reverse(rows.begin(), rows.end());
  const NuCEstimate r = estimate_nu_c(rows);
  EXPECT_NEAR(r.z_nu_c, 0.845, 1e-12);
  EXPECT_NEAR(r.p_nu_c, kNuC, 1e-9);
}

TEST(NuC, ASweepThatNeverJamsSaysSo) {
  const NuCEstimate r = estimate_nu_c(synthetic_sweep(0.80));
  EXPECT_FALSE(r.found);
  EXPECT_FALSE(r.z_found);
  EXPECT_FALSE(r.p_found);
  EXPECT_NE(r.summary.find("nu_c not found"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("below the transition"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("protocol.nu_end"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("0.8000"), std::string::npos) << r.summary;  // how far it got
}

TEST(NuC, NoRowsSaysSo) {
  const NuCEstimate r = estimate_nu_c({});
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.summary.find("no relaxed state"), std::string::npos) << r.summary;
}

TEST(NuC, RigidFromTheFirstStateIsAnUpperBound) {
  std::vector<Measurement> rows = synthetic_sweep(0.90);
  rows.erase(rows.begin(), rows.begin() + 11);  // starts at 0.86, already jammed
  const NuCEstimate r = estimate_nu_c(rows);
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.z_found);
  EXPECT_FALSE(r.z_bracketed);
  EXPECT_NEAR(r.z_above, 0.86, 1e-12);
  EXPECT_TRUE(r.p_found);
  EXPECT_NEAR(r.p_nu_c, kNuC, 1e-9);
  EXPECT_NE(r.summary.find("nu_c <= 0.860"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("protocol.nu_start"), std::string::npos) << r.summary;
}

TEST(NuC, ZOnsetWithoutEnoughPressureStates) {
  std::vector<Measurement> rows = synthetic_sweep(0.85);  // one state above the onset
  const NuCEstimate r = estimate_nu_c(rows);
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.z_bracketed);
  EXPECT_FALSE(r.p_found);
  EXPECT_NEAR(r.nu_c, 0.845, 1e-12);
  EXPECT_NE(r.summary.find("no pressure fit"), std::string::npos) << r.summary;
}

// A backbone with enough contacts per grain to pass the old "Z_rf >= 3" rule but
// fewer contacts than its free directions (hypostatic) is not rigid: the onset
// rule never fires on it, wherever it stands in the sweep.
TEST(NuC, NeverFiresOnAHypostaticBackbone) {
  std::vector<Measurement> rows = synthetic_sweep(0.90);
  for (Measurement& m : rows)
    if (std::abs(m.nu - 0.85) < 1e-9 || std::abs(m.nu - 0.86) < 1e-9) {
      m.z_rattler_free = 3.7;
      m.rattlers = 20;
      m.isostatic_excess = -30;  // N_c < 2 N': floppy
    }
  const NuCEstimate r = estimate_nu_c(rows);
  ASSERT_TRUE(r.z_found);
  EXPECT_NEAR(r.z_below, 0.86, 1e-12);
  EXPECT_NEAR(r.z_above, 0.87, 1e-12);
  // Only hypostatic backbones in the whole sweep: no onset at all.
  for (Measurement& m : rows)
    if (std::isfinite(m.isostatic_excess)) m.isostatic_excess = -1;
  EXPECT_FALSE(estimate_nu_c(rows).z_found);
}

// Rigidity that comes and goes under compression is a transient: the onset is the
// first rigid state after the last one that is not.
TEST(NuC, OnsetIsRigidForGood) {
  std::vector<Measurement> rows = synthetic_sweep(0.90);
  for (Measurement& m : rows)
    if (std::abs(m.nu - 0.80) < 1e-9) m.isostatic_excess = 2, m.z_rattler_free = 4.02, m.rattlers = 60;
  const NuCEstimate r = estimate_nu_c(rows);
  EXPECT_NEAR(r.z_above, 0.85, 1e-12);
  EXPECT_NEAR(r.z_below, 0.84, 1e-12);
}

// States that are not at rest are left out, and the sentence says how many.
TEST(NuC, StatesNotAtRestAreLeftOut) {
  std::vector<Measurement> rows = synthetic_sweep(0.90);
  for (Measurement& m : rows)
    if (std::abs(m.nu - 0.85) < 1e-9) m.at_rest = 0;
  const NuCEstimate r = estimate_nu_c(rows);
  EXPECT_EQ(r.rows_not_at_rest, 1);
  EXPECT_EQ(r.rows_at_rest, static_cast<int>(rows.size()) - 1);
  EXPECT_NEAR(r.z_above, 0.86, 1e-12);  // 0.85 was not read
  EXPECT_NEAR(r.z_below, 0.84, 1e-12);
  EXPECT_NE(r.summary.find("1 of 16 states were not at rest"), std::string::npos) << r.summary;
  for (Measurement& m : rows) m.at_rest = 0;
  const NuCEstimate none = estimate_nu_c(rows);
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.summary.find("protocol.rest = \"certified\""), std::string::npos) << none.summary;
}

// When the fit cannot be made, the sentence names the real reason.
TEST(NuC, PressureFitNamesWhyItCannotFit) {
  std::vector<Measurement> rows = synthetic_sweep(0.90);
  // Falling pressure above the onset: a slope <= 0 (the periodic preset's seed 1
  // once said "fewer than 2 states" here).
  for (Measurement& m : rows)
    if (m.nu > kNuC) m.pressure_top = m.pressure_bottom = 0.1 - m.nu * 0.1;
  const NuCEstimate falling = estimate_nu_c(rows);
  EXPECT_FALSE(falling.p_found);
  EXPECT_NE(falling.p_reason.find("does not rise with nu"), std::string::npos) << falling.p_reason;
  EXPECT_NE(falling.summary.find("does not rise with nu"), std::string::npos) << falling.summary;
  // Only one state above the floor.
  const NuCEstimate one = estimate_nu_c(synthetic_sweep(0.85));
  EXPECT_NE(one.p_reason.find("1 state at rest from the onset on"), std::string::npos) << one.p_reason;
}

TEST(NuC, RowPressure) {
  Measurement m;
  m.pressure_top = 1.0;
  m.pressure_bottom = 3.0;
  m.pressure_virial = 5.0;
  EXPECT_EQ(row_pressure(m, false), 2.0);
  EXPECT_EQ(row_pressure(m, true), 5.0);
}

}  // namespace
