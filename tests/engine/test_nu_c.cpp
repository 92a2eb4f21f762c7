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

// A sweep from 0.75 in steps of 0.01 up to nu_end: below kNuC every grain is a
// rattler and the pressure is round-off noise well below the floor; above it a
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
  EXPECT_NE(r.summary.find("between nu = 0.840 and 0.850"), std::string::npos) << r.summary;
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

TEST(NuC, RowPressure) {
  Measurement m;
  m.pressure_top = 1.0;
  m.pressure_bottom = 3.0;
  m.pressure_virial = 5.0;
  EXPECT_EQ(row_pressure(m, false), 2.0);
  EXPECT_EQ(row_pressure(m, true), 5.0);
}

}  // namespace
