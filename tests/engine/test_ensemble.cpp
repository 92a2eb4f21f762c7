// Ensembles (ensemble.hpp, power_law.hpp): the fits recover known exponents from
// synthetic data, exact and noisy; a member of a small scene is measured from
// its own nu_J, its pressure rising as the harmonic law says, and stops when told;
// the fit of the members' means keeps values below zero.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <thread>
#include <utility>

#include "granular/ensemble.hpp"
#include "granular/error.hpp"
#include "granular/observables.hpp"
#include "granular/presets.hpp"

namespace {

using namespace granular;

std::vector<double> log_spaced(double a, double b, int n) {
  std::vector<double> x;
  for (int k = 0; k < n; ++k) x.push_back(a * std::pow(b / a, k / (n - 1.0)));
  return x;
}

TEST(PowerLaw, AnExactPowerLawIsRecovered) {
  const std::vector<double> x = log_spaced(1e-4, 3e-2, 6);
  std::vector<double> y;
  for (double v : x) y.push_back(2.5 * std::pow(v, 0.5));
  const PowerFit f = fit_power_law(x, y);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_NEAR(f.exponent, 0.5, 1e-12);
  EXPECT_NEAR(f.prefactor, 2.5, 1e-10);
  EXPECT_NEAR(f.exponent_stderr, 0.0, 1e-10);
  EXPECT_EQ(f.points, 6);
}

TEST(PowerLaw, PointsWithoutALogarithmAreLeftOutAndCounted) {
  const PowerFit f = fit_power_law({1e-3, 1e-2, 0.0, 1e-1, 2e-1}, {1e-3, 1e-2, 5.0, -1.0, NAN});
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_EQ(f.points, 2);
  EXPECT_EQ(f.left_out, 3);
  EXPECT_NEAR(f.exponent, 1.0, 1e-12);
  const PowerFit none = fit_power_law({1e-3, 1e-2}, {0.0, -1.0});
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.reason.find("fewer than 2"), std::string::npos) << none.reason;
  EXPECT_FALSE(fit_power_law({1e-3, 1e-3}, {1.0, 2.0}).ok);
}

// Sixteen members, each with its own prefactor and 10 % scatter, psi = 1 and
// beta = 1/2: the pooled exponents land within three bootstrap errors of the
// truth, and the errors are what the scatter makes them (neither 0 nor huge).
TEST(PowerLaw, ANoisyEnsembleGivesTheExponentsWithinTheirBootstrapErrors) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1), spread(0.0, 0.3);
  for (const double truth : {1.0, 0.5}) {
    SCOPED_TRACE(truth);
    std::vector<PowerSeries> members;
    for (int m = 0; m < 16; ++m) {
      PowerSeries s;
      s.x = log_spaced(1e-4, 3e-2, 6);
      const double a = std::exp(spread(rng));
      for (double v : s.x) s.y.push_back(a * std::pow(v, truth) * std::exp(noise(rng)));
      members.push_back(s);
    }
    const PooledFit p = fit_pooled(members, 400, 3);
    ASSERT_TRUE(p.fit.ok) << p.fit.reason;
    EXPECT_EQ(p.fit.points, 96);
    EXPECT_GT(p.resamples, 390);
    EXPECT_GT(p.exponent_err, 0.002);
    EXPECT_LT(p.exponent_err, 0.05);
    EXPECT_NEAR(p.fit.exponent, truth, 3.0 * p.exponent_err);
    // The same generator seed, the same error: a report made twice agrees.
    EXPECT_EQ(fit_pooled(members, 400, 3).exponent_err, p.exponent_err);
  }
}

// A member below zero at some x (a negative shear modulus) keeps its place in
// the mean: the fit of the means recovers the law the means follow.
TEST(PowerLaw, TheFitOfTheMeansKeepsValuesBelowZero) {
  const std::vector<double> x = log_spaced(1e-4, 3e-2, 6);
  std::vector<PowerSeries> members(3);
  for (std::size_t m = 0; m < 3; ++m) {
    members[m].x = x;
    for (double v : x) members[m].y.push_back(std::sqrt(v) * (m == 0 ? -1.0 : m == 1 ? 2.0 : 2.0));
  }
  members[2].y[3] = NAN;  // no value: the mean there is of the other two
  const PowerSeries means = member_means(members);
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(means.y[i], (i == 3 ? 0.5 : 1.0) * std::sqrt(x[i]), 1e-15) << i;
  const PooledFit f = fit_means(members, 200, 4);
  ASSERT_TRUE(f.fit.ok) << f.fit.reason;
  EXPECT_EQ(f.fit.points, 6);
  const PowerFit direct = fit_power_law(means.x, means.y);
  EXPECT_EQ(f.fit.exponent, direct.exponent);
  EXPECT_GT(f.resamples, 0);
  // A pooled fit of the logarithms would have dropped the negative member.
  EXPECT_EQ(fit_pooled(members, 10, 4).fit.left_out, 6 + 1);
}

TEST(Ensemble, AMemberIsMeasuredFromItsOwnJammingPoint) {
  const Settings scene = load_preset("seed");
  EnsembleOptions o;
  const MemberResult r = run_member(scene, EnsembleMember{3, 0}, o);
  EXPECT_EQ(r.grains, scene.grains.count);
  EXPECT_GT(r.nu_j, 0.78);
  EXPECT_LT(r.nu_j, 0.90);
  EXPECT_LE(r.nu_j - r.nu_unjammed, o.tolerance * (1 + 1e-9));
  EXPECT_GE(r.excess_at_j, 0.0) << "the state at nu_J is rigid";
  // The search decompresses the sweep's first jammed state (jamming.hpp, From a
  // sweep): nu_J lies at or below it and above the sweep's start.
  const auto first_jammed = std::find_if(r.rows.begin(), r.rows.end(), [](const Measurement& m) {
    return rigid_backbone(m) && row_pressure(m, false) > 1e-6;
  });
  ASSERT_NE(first_jammed, r.rows.end()) << "the seed's sweep jams below nu = 0.90";
  EXPECT_LE(r.nu_j, first_jammed->nu + 1e-12);
  EXPECT_GE(r.nu_j, scene.protocol.nu_start);
  ASSERT_EQ(r.above.size(), o.dnu.size());
  for (std::size_t k = 0; k < r.above.size(); ++k) {
    EXPECT_NEAR(r.above[k].nu, r.nu_j + o.dnu[k], 1e-12);
    EXPECT_GT(r.above[k].pressure, 0.0);
    if (k > 0) {
      EXPECT_GT(r.above[k].pressure, r.above[k - 1].pressure) << "compressed further, pressed harder";
    }
  }
  // Harmonic springs: the pressure grows linearly with the distance from nu_J
  // (van Hecke 2010), and the excess contacts as its square root; 100 grains
  // scatter, so wide bands, which a wrong force law or a wrong nu_J leaves.
  ASSERT_TRUE(r.psi.ok) << r.psi.reason;
  EXPECT_GT(r.psi.exponent, 0.8);
  EXPECT_LT(r.psi.exponent, 1.3);
  ASSERT_TRUE(r.beta.ok) << r.beta.reason;
  EXPECT_GT(r.beta.exponent, 0.3);
  EXPECT_LT(r.beta.exponent, 0.8);
  // The contacts above the isostatic count, the same law without the excess the
  // state at nu_J already holds: near 1/2.
  ASSERT_TRUE(r.beta_iso.ok) << r.beta_iso.reason;
  EXPECT_GT(r.beta_iso.exponent, 0.3);
  EXPECT_LT(r.beta_iso.exponent, 0.7);
  for (const AbovePoint& a : r.above) EXPECT_GE(a.isostatic_excess, r.excess_at_j) << "compression adds contacts";
  const PowerSeries e = excess_series(r);
  ASSERT_EQ(e.y.size(), r.above.size());
  for (std::size_t k = 0; k < e.y.size(); ++k) EXPECT_EQ(e.y[k], r.above[k].isostatic_excess);
  EXPECT_FALSE(r.rows.empty());
  EXPECT_GT(r.steps, 0);
}

TEST(Ensemble, AMemberStopsWhenTold) {
  std::atomic<bool> stop{true};
  EXPECT_THROW(run_member(load_preset("seed"), EnsembleMember{1, 0}, EnsembleOptions{}, &stop), MemberInterrupted);
}

TEST(Ensemble, SizesScaleTheBoxAndBadInputIsNamed) {
  const Settings scene = load_preset("periodic");
  const Settings big = member_settings(scene, EnsembleMember{5, 4 * scene.grains.count});
  EXPECT_NEAR(big.box.width, 2.0 * scene.box.width, 1e-12);
  EXPECT_EQ(big.box.aspect, scene.box.aspect);
  EXPECT_EQ(big.grains.radii.seed, 5u);
  try {
    member_settings(scene, EnsembleMember{1, 3});
    FAIL() << "3 grains accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a size of 3 grains"), std::string::npos) << e.what();
  }
  try {
    member_settings(scene, EnsembleMember{1, 20'000'000});
    FAIL() << "2e7 grains accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grains.count"), std::string::npos) << e.what();
  }
  EnsembleOptions o;
  o.dnu = {1e-3, 1e-4};
  ASSERT_FALSE(o.validate().empty());
  EXPECT_NE(o.validate().front().find("increase"), std::string::npos);
  o.dnu = {1e-4, 1e-3};
  o.tolerance = 1e-3;
  ASSERT_FALSE(o.validate().empty());
  EXPECT_NE(o.validate().front().find("below the finder's tolerance"), std::string::npos);
  // Below a double's resolution the finder's bisection never ended (issue 31, item 8).
  o.dnu = {1e-4, 1e-3};
  o.tolerance = 1e-17;
  ASSERT_FALSE(o.validate().empty());
  EXPECT_NE(o.validate().front().find("--tolerance 1e-17: below what a double resolves"), std::string::npos)
      << o.validate().front();
  JamOptions j;
  j.nu_low = 0.75;
  j.nu_high = 0.9;
  j.tolerance = 1e-17;
  ASSERT_EQ(j.validate().size(), 1u);
  EXPECT_NE(j.validate().front().find("give at least 8.88e-16"), std::string::npos) << j.validate().front();
  j.tolerance = finest_jam_tolerance(0.9);
  EXPECT_TRUE(j.validate().empty());
}

}  // namespace

namespace {

// Members share nothing: two at once on two threads give what each gives alone,
// bit for bit (the tsan preset runs this under ThreadSanitizer).
TEST(EnsembleThreads, TwoMembersAtOnceEqualEachAlone) {
  const granular::Settings scene = granular::load_preset("seed");
  granular::EnsembleOptions o;
  o.tolerance = 1e-3;
  o.dnu = {1e-3, 1e-2};
  const granular::MemberResult a = granular::run_member(scene, {1, 0}, o);
  const granular::MemberResult b = granular::run_member(scene, {2, 0}, o);
  granular::MemberResult pa, pb;
  std::thread ta([&] { pa = granular::run_member(scene, {1, 0}, o); });
  std::thread tb([&] { pb = granular::run_member(scene, {2, 0}, o); });
  ta.join();
  tb.join();
  for (const auto& [alone, together] : {std::pair{&a, &pa}, std::pair{&b, &pb}}) {
    EXPECT_EQ(alone->nu_j, together->nu_j);
    EXPECT_EQ(alone->z_c, together->z_c);
    EXPECT_EQ(alone->steps, together->steps);
    ASSERT_EQ(alone->above.size(), together->above.size());
    for (std::size_t k = 0; k < alone->above.size(); ++k) EXPECT_EQ(alone->above[k].pressure, together->above[k].pressure);
  }
  EXPECT_NE(a.nu_j, b.nu_j) << "two seeds, two packings";
}

}  // namespace
