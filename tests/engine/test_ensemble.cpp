// Ensembles (ensemble.hpp, power_law.hpp): the fits recover known exponents from
// synthetic data, exact and noisy; a member of a small scene is measured from
// its own nu_J, its pressure rising as the harmonic law says, its states' mechanics
// are measure_mechanics of those states, the summary's moduli and omega* are
// fits of the members' means, and a member stops when told.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <thread>
#include <utility>

#include "granular/ensemble.hpp"
#include "granular/error.hpp"
#include "granular/mechanics.hpp"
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

// Each state above nu_J carries measure_mechanics of that state (the scene's
// masses, D(omega) by inertia counts), periodic and between walls.
TEST(Ensemble, AMembersMechanicsAreThoseOfItsStates) {
  for (const auto& [preset, grains] : {std::pair{"periodic", 120}, std::pair{"seed", 0}}) {
    SCOPED_TRACE(preset);
    const Settings scene = load_preset(preset);
    EnsembleOptions o;
    o.tolerance = 1e-3;
    o.dnu = {1e-3, 1e-2, 3e-2};
    std::vector<std::pair<AbovePoint, World>> seen;
    const MemberResult r = run_member(scene, EnsembleMember{2, grains}, o, nullptr,
                                      [&](const AbovePoint& a, const World& w) { seen.emplace_back(a, w); });
    const bool periodic = scene.box.boundary == Boundary::Periodic;
    EXPECT_EQ(r.periodic, periodic);
    ASSERT_EQ(seen.size(), o.dnu.size());
    ASSERT_EQ(r.above.size(), o.dnu.size());
    double mechanics = 0.0;
    for (std::size_t k = 0; k < seen.size(); ++k) {
      SCOPED_TRACE(k);
      const AbovePoint& a = r.above[k];
      const World& w = seen[k].second;
      // The scene's masses (the area rule), not the minimiser's one inertia.
      const State& st = w.state();
      for (int i = 1; i < st.n_free; ++i)
        EXPECT_NEAR(st.mass[i] / (st.radius[i] * st.radius[i]), st.mass[0] / (st.radius[0] * st.radius[0]), 1e-12);
      MechanicsOptions mo;
      mo.spectrum = true;
      mo.count_modes = true;
      mo.mode_vectors = false;
      mo.participation = false;
      const Mechanics m = measure_mechanics(w, mo);
      EXPECT_EQ(a.backbone, m.moduli.backbone);
      EXPECT_GT(a.backbone, 0);
      if (periodic) {
        EXPECT_EQ(a.bulk, m.moduli.bulk);
        EXPECT_EQ(a.shear_simple, m.moduli.shear_simple);
        EXPECT_EQ(a.shear_pure, m.moduli.shear_pure);
        EXPECT_EQ(a.shear(true), 0.5 * (m.moduli.shear_simple + m.moduli.shear_pure));
        EXPECT_EQ(a.compression(true), m.moduli.bulk);
        EXPECT_TRUE(std::isnan(a.wall_normal_stiffness));
      } else {
        EXPECT_EQ(a.wall_normal_stiffness, m.moduli.wall_normal_stiffness);
        EXPECT_EQ(a.wall_shear_stiffness, m.moduli.wall_shear_stiffness);
        EXPECT_EQ(a.shear(false), m.moduli.wall_shear_stiffness);
        EXPECT_TRUE(std::isnan(a.bulk));
      }
      EXPECT_EQ(a.lowest_eigenvalue, m.lowest_eigenvalue);
      EXPECT_EQ(a.negative_modes, m.negative_modes);
      EXPECT_EQ(a.polish_steps, m.polish_steps);
      if (std::isnan(m.omega_star)) EXPECT_TRUE(std::isnan(a.omega_star));
      else EXPECT_EQ(a.omega_star, m.omega_star);
      const ModeCounts c = mode_counts(m.dos);
      EXPECT_EQ(a.modes.first_bin, c.first_bin);
      EXPECT_EQ(a.modes.count, c.count);
      long long modes = 0;
      for (long long n : a.modes.count) modes += n;
      EXPECT_EQ(modes, 2LL * a.backbone - (periodic ? 2 : 0) - m.negative_modes);
      EXPECT_EQ(m.dos_method.rfind("inertia counts", 0), 0u) << m.dos_method;
      EXPECT_EQ(seen[k].first.shear(periodic), a.shear(periodic));  // the observer saw the point as kept
      mechanics += a.mechanics_seconds;
    }
    EXPECT_NEAR(r.mechanics_seconds, mechanics, 1e-9);
    EXPECT_LE(r.mechanics_seconds, r.seconds);
  }
}

// A synthetic state: G_simple, G_pure and B as given, and D(omega) with a
// plateau from w_star to 1, falling linearly below it (so half the plateau at
// w_star / 2) from three bins below w_star (or from 10^(first_bin / 8)), and a
// peak of three times the plateau from 1 to 3 (counts on the shared grid).
AbovePoint synthetic_point(double dnu, double g_simple, double g_pure, double bulk, double w_star,
                           int first_bin = 1000) {
  AbovePoint a;
  a.dnu = dnu, a.backbone = 100;
  a.shear_simple = g_simple, a.shear_pure = g_pure, a.bulk = bulk;
  a.modes.first_bin = first_bin != 1000 ? first_bin : static_cast<int>(std::floor(8 * std::log10(w_star))) - 6;
  for (int k = a.modes.first_bin; k < 4; ++k) {
    const double lo = std::pow(10.0, k / 8.0), hi = std::pow(10.0, (k + 1) / 8.0), w = std::sqrt(lo * hi);
    const double d = w < w_star ? w / w_star : w < 1.0 ? 1.0 : 3.0;
    a.modes.count.push_back(std::llround(200000.0 * d * (hi - lo)));  // a pooled D's worth of modes
  }
  a.omega_star = omega_star(pooled_density_of_states({&a.modes}));
  return a;
}

// The summary's G, B and omega* exponents are the fits of the members' means
// (of the pooled D(omega) for omega*), negatives kept and counted.
TEST(Ensemble, TheSummarysMechanicsAreFitsOfTheMembersMeans) {
  const std::vector<double> dnu = {1e-3, 3.162e-3, 1e-2, 3.162e-2};
  std::vector<MemberResult> m(3);
  for (std::size_t i = 0; i < m.size(); ++i) {
    m[i].grains = 100, m[i].member = {i + 1, 100}, m[i].periodic = true;
    for (double d : dnu) {
      const double g = (1.0 + 0.2 * i) * std::sqrt(d);
      // Member 0 resists simple shear not at all at the smallest dnu.
      const double gs = i == 0 && d == dnu.front() ? -0.5 * g : 1.1 * g;
      m[i].above.push_back(synthetic_point(d, gs, 2.0 * g - gs, 0.4 + 0.1 * i + d, 0.3 * std::sqrt(d)));
    }
  }
  const EnsembleSummary e = summarise(m, 100);
  std::vector<PowerSeries> g;
  for (const MemberResult& r : m) g.push_back(shear_series(r));
  const PowerSeries means = member_means(g);
  for (std::size_t k = 0; k < dnu.size(); ++k) EXPECT_NEAR(means.y[k], 1.2 * std::sqrt(dnu[k]), 1e-12);
  ASSERT_TRUE(e.shear.fit.ok) << e.shear.fit.reason;
  EXPECT_EQ(e.shear.fit.exponent, fit_power_law(means.x, means.y).exponent);
  EXPECT_NEAR(e.shear.fit.exponent, 0.5, 1e-9);
  EXPECT_GT(e.shear.exponent_err, 0.0);
  EXPECT_EQ(e.states, 12);
  EXPECT_EQ(e.shear_simple_negative, 1);
  EXPECT_EQ(e.shear_pure_negative, 0);
  EXPECT_EQ(e.shear_negative, 0);
  // B over every state; its means at each dnu from 0.5 + 1e-3 to 0.5 + 0.03162.
  EXPECT_NEAR(e.bulk_mean, 0.5 + (1e-3 + 3.162e-3 + 1e-2 + 3.162e-2) / 4, 1e-12);
  EXPECT_NEAR(e.bulk_ratio, (0.5 + 3.162e-2) / (0.5 + 1e-3), 1e-12);
  EXPECT_GT(e.bulk_sd, 0.05);
  EXPECT_LT(std::fabs(e.compression.fit.exponent), 0.05);
  // omega*: every state's is resolved here, and the pooled D's is half the
  // synthetic w_star = 0.3 dnu^(1/2).
  std::vector<const MemberResult*> all;
  for (const MemberResult& r : m) all.push_back(&r);
  std::vector<double> pooled;
  for (std::size_t k = 0; k < dnu.size(); ++k) {
    pooled.push_back(pooled_omega_star(all, k));
    EXPECT_NEAR(std::log(pooled.back() / (0.15 * std::sqrt(dnu[k]))), 0.0, 0.15) << k;
    EXPECT_EQ(pooled.back(), e.omega_star_pooled.y[k]);
  }
  ASSERT_TRUE(e.omega_star.fit.ok) << e.omega_star.fit.reason;
  EXPECT_EQ(e.omega_star.fit.exponent, fit_power_law(dnu, pooled).exponent);
  EXPECT_NEAR(e.omega_star.fit.exponent, 0.5, 0.1);
  EXPECT_EQ(e.omega_star_unresolved, 0);
  std::vector<PowerSeries> w;
  for (const MemberResult& r : m) w.push_back(omega_star_series(r));
  EXPECT_EQ(e.omega_star_seeds.fit.exponent, fit_means(w, 1).fit.exponent);
  // A state whose D is on its plateau from the lowest bin: omega* is not
  // resolved (NaN) and is left out.
  const AbovePoint flat = synthetic_point(1e-4, 1, 1, 1, 1e-4, -24);
  EXPECT_FALSE(flat.omega_star_resolved());
  EXPECT_TRUE(std::isnan(flat.omega_star));
  MemberResult one;
  one.above = {flat};
  EXPECT_TRUE(std::isnan(omega_star_series(one).y[0]));
  EXPECT_TRUE(m[0].above[0].omega_star_resolved());
}

TEST(Ensemble, PooledCountsAddUpBinByBin) {
  ModeCounts a{-3, {1, 2, 3}}, b{-1, {4, 0, 5}};
  const DensityOfStates d = pooled_density_of_states({&a, &b});
  ASSERT_EQ(d.count, (std::vector<long long>{1, 2, 7, 0, 5}));
  EXPECT_NEAR(d.lower.front(), std::pow(10.0, -3.0 / 8), 1e-15);
  EXPECT_NEAR(d.upper.back(), std::pow(10.0, 2.0 / 8), 1e-14);
  double integral = 0;
  for (std::size_t k = 0; k < d.density.size(); ++k) integral += d.density[k] * (d.upper[k] - d.lower[k]);
  EXPECT_NEAR(integral, 1.0, 1e-12);
  const ModeCounts back = mode_counts(d);
  EXPECT_EQ(back.first_bin, -3);
  EXPECT_EQ(back.count, d.count);
  EXPECT_TRUE(pooled_density_of_states({}).density.empty());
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
