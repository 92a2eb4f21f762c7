// The time-step bound scene validation enforces (scene_builder.hpp,
// stability_bound) and long-run energy behaviour.
//
//  - The bound's formula, and that a scene at or above it is refused with a
//    message naming the bound and the fix, just below it accepted.
//  - The bound is safe where it matters: on the seed preset's densest relaxed
//    state every damping velocity runs 20000 steps at 0.999 x the bound, also
//    after an unrelaxed 10% affine overcompression, and the whole seed sweep runs
//    at it; three times the bound breaks within 4000 steps (so the state is stiff
//    enough to tell).
//  - Long runs, short versions of bench_stability --long: undamped, the energy of
//    a heated dense packing stays bounded with no drift beyond a small bound;
//    damped, under cycles of compression and expansion, the ledger residual stays
//    within beta dt of the gross work done.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>

#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"
#include "granular/scene_builder.hpp"
#include "neighbour_list.hpp"

namespace {

using granular::DampingVelocity;
using granular::Error;
using granular::ErrorKind;
using granular::State;
using granular::World;

constexpr DampingVelocity kSchemes[] = {DampingVelocity::HalfStep, DampingVelocity::Predicted,
                                        DampingVelocity::Corrected};

// The seed preset's relaxed states at nu = 0.85 and 0.90, as the sweep left them.
struct SeedStates {
  std::optional<World> at_085, at_090;
};
const SeedStates& seed_states() {
  static const SeedStates st = [] {
    SeedStates s;
    granular::Experiment e(granular::load_preset("seed"));
    while (!e.done())
      e.advance(100000, [&](const granular::Measurement& m, const World& w) {
        if (std::abs(m.nu - 0.85) < 1e-9) s.at_085.emplace(w);
        s.at_090.emplace(w);
      });
    return s;
  }();
  return st;
}

std::vector<granular::Measurement> sweep_rows(const granular::Settings& s) {
  granular::Experiment e(s);
  while (!e.done()) e.advance(100000);
  return e.rows();
}

double m_ij_min_of(const World& w) {
  double lo = 0, hi = 0;
  granular::reduced_mass_range(w.state(), lo, hi);
  return lo;
}

// Steps until the guard throws (-1: it did not within `steps`).
long long steps_to_divergence(World w, long long steps) {
  for (long long k = 1; k <= steps; ++k) {
    try {
      w.step();
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Divergence);
      return k;
    }
  }
  return -1;
}

TEST(StabilityBound, Formula) {
  const double m = 0.1;
  const double pair = 2.0 * std::sqrt(m);
  EXPECT_DOUBLE_EQ(granular::stability_bound(1.0, 0.0, m), granular::kSpringFraction * pair);
  EXPECT_NEAR(granular::stability_bound(4.0, 0.0, m), 0.5 * granular::stability_bound(1.0, 0.0, m), 1e-15);
  for (DampingVelocity d : kSchemes) {
    const double g = d == DampingVelocity::Predicted ? granular::kDashpotLimitPredicted : granular::kDashpotLimitHalfStep;
    double prev = INFINITY;
    for (double gamma : {0.0, 0.1, 1.0, 10.0, 100.0, 1e4}) {
      const double b = granular::stability_bound(1.0, gamma, m, d);
      EXPECT_LT(b, prev) << "the bound must fall as gamma_n rises";
      prev = b;
      // On the bound: (dt / dt_s)^2 + gamma dt / g = 1.
      const double r = b / (granular::kSpringFraction * pair);
      EXPECT_NEAR(r * r + gamma * b / g, 1.0, 1e-12);
      // stability_gamma_bound inverts it.
      if (gamma > 0) {
        EXPECT_NEAR(granular::stability_gamma_bound(1.0, b, m, d), gamma, 1e-9 * gamma);
      }
    }
    EXPECT_NEAR(granular::stability_bound(1.0, 1e6, m, d) * 1e6, g, 1e-6);  // dashpot alone: gamma dt < g
  }
  EXPECT_EQ(granular::stability_gamma_bound(1.0, 0.5 * pair, m), 0.0);  // dt itself past the undamped bound
}

// Every damping velocity, several gamma_n: 0.999 x the bound builds, the bound
// and 1.5 x it are refused, with a message naming the value, the bound and a fix
// that is itself accepted.
TEST(StabilityBound, SceneRefusesDtAtOrAboveIt) {
  for (DampingVelocity d : kSchemes)
    for (double gamma : {0.0, 1.0, 1.5, 5.0}) {
      granular::Settings s = granular::load_preset("seed", {"contact.gamma_n=" + std::to_string(gamma)});
      s.time.damping_velocity = d;
      SCOPED_TRACE(std::string(granular::to_string(d)) + ", gamma_n = " + std::to_string(gamma));
      const granular::InitialScene base = granular::build_scene(s);
      const double bound = base.stability.dt_max;
      EXPECT_DOUBLE_EQ(bound, granular::stability_bound(1.0, gamma, base.stability.m_ij_min, d));
      EXPECT_DOUBLE_EQ(base.stability.pair_bound, 2.0 * std::sqrt(base.stability.m_ij_min));
      s.time.dt = 0.999 * bound;
      EXPECT_NO_THROW(granular::build_scene(s));
      for (double factor : {1.0, 1.5}) {
        s.time.dt = factor * bound;
        try {
          granular::build_scene(s);
          ADD_FAILURE() << "dt = " << factor << " x the bound was accepted";
        } catch (const Error& e) {
          EXPECT_EQ(e.kind(), ErrorKind::Scene);
          const std::string msg = e.what();
          char bound_text[32];
          std::snprintf(bound_text, sizeof bound_text, "dt < %.6g", bound);
          for (const char* part : {"cannot be stable", "contact.gamma_n", "time.damping_velocity", "smallest pair",
                                   "2 sqrt(m_ij/k_n)", "bench_stability", "use time.dt <= "})
            EXPECT_NE(msg.find(part), std::string::npos) << "missing \"" << part << "\" in: " << msg;
          EXPECT_NE(msg.find(bound_text), std::string::npos) << msg;
          const double fix = std::atof(msg.c_str() + msg.find("use time.dt <= ") + 15);
          EXPECT_LT(fix, bound);
          EXPECT_GT(fix, 0.99 * bound);
          granular::Settings fixed = s;
          fixed.time.dt = fix;
          EXPECT_NO_THROW(granular::build_scene(fixed));
        }
      }
    }
}

// Too much damping for the scene's own dt: refused, and the gamma_n it names is
// accepted.
TEST(StabilityBound, SceneRefusesTooMuchDampingAndNamesTheGamma) {
  granular::Settings s = granular::load_preset("seed", {"contact.gamma_n=30"});
  try {
    granular::build_scene(s);
    FAIL() << "gamma_n = 30 at dt = 0.02 t_col was accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    const std::size_t at = msg.find("or contact.gamma_n <= ");
    ASSERT_NE(at, std::string::npos) << msg;
    const double gamma = std::atof(msg.c_str() + at + 22);
    EXPECT_GT(gamma, 1.0);
    EXPECT_LT(gamma, 30.0);
    s.contact.gamma_n = gamma;
    EXPECT_NO_THROW(granular::build_scene(s));
  }
}

TEST(StabilityBound, WarnsThatUndampedCoarseStepsHeat) {
  auto heats = [](const granular::InitialScene& sc) {
    for (const auto& w : sc.warnings)
      if (w.find("heats") != std::string::npos) return true;
    return false;
  };
  granular::Settings s = granular::load_preset("seed", {"contact.gamma_n=0"});
  EXPECT_FALSE(heats(granular::build_scene(s))) << "the default dt is fine undamped";
  const granular::InitialScene sc = granular::build_scene(s);
  s.time.dt = 0.15 * sc.stability.pair_bound;
  EXPECT_TRUE(heats(granular::build_scene(s)));
  s.contact.gamma_n = 1.0;
  EXPECT_FALSE(heats(granular::build_scene(s)));
}

// The densest seed state (nu = 0.90, Z = 4.5; its stiffest mode sets 0.79 x the
// pair bound): 0.999 x the bound, each damping velocity at gamma_n = 1 and
// undamped, runs 20000 steps (5000 undamped: see the heating warning), also after
// an unrelaxed 10% affine overcompression; 3 x the bound diverges.
TEST(StabilityBound, SafeOnTheDensestSeedState) {
  const World& base = *seed_states().at_090;
  const double m = m_ij_min_of(base), k = base.settings().law.k_n;
  for (DampingVelocity d : kSchemes)
    for (double gamma : {1.0, 0.0}) {
      if (gamma == 0.0 && d != DampingVelocity::HalfStep) continue;
      SCOPED_TRACE(std::string(granular::to_string(d)) + ", gamma_n = " + std::to_string(gamma));
      const double bound = granular::stability_bound(k, gamma, m, d);
      const long long steps = gamma > 0 ? 20000 : 5000;
      for (double strain : {0.0, 0.1}) {
        World w = base;
        w.set_damping_velocity(d);
        w.set_gamma(gamma);
        w.set_dt(0.999 * bound);
        if (strain > 0) w.scale_affine(1.0, 1.0 - strain);
        EXPECT_EQ(steps_to_divergence(w, steps), -1) << "strain " << strain;
      }
      World w = base;
      w.set_damping_velocity(d);
      w.set_gamma(gamma);
      w.set_dt(3.0 * bound);
      const long long k_div = steps_to_divergence(w, 4000);
      std::printf("[stability] %s, gamma_n = %g: bound %.4g (%.3f x 2 sqrt(m_ij/k_n)); at 3 x the bound the guard "
                  "stops it at step %lld\n",
                  granular::to_string(d), gamma, bound, bound / (2.0 * std::sqrt(m / k)), k_div);
      EXPECT_GT(k_div, 0);
    }
}

// The seed preset's whole sweep at 0.999 x the bound: it finishes with its 16
// rows, nu_c near the default dt's 0.844, and E never rises between wall moves.
// At dt just below the bound the seed's dashpot MD (its literal protocol) sweeps
// with the energy never rising between wall moves; the default, certified
// relaxation (FIRE's step capped at its own bound) finds nu_c where the default
// dt does.
TEST(StabilityBound, SeedSweepRunsAtTheBound) {
  granular::Settings s = granular::load_preset("seed", {"protocol.relaxation=dashpot", "protocol.rest=kinetic"});
  s.time.dt = 0.999 * granular::build_scene(s).stability.dt_max;
  granular::Experiment e(s);
  double e_min = e.world().ledger().total(), w_seen = e.world().ledger().external_work, max_rise = 1.0;
  while (!e.done()) {
    e.advance(1);
    const auto& l = e.world().ledger();
    if (l.external_work != w_seen) w_seen = l.external_work, e_min = l.total();
    max_rise = std::max(max_rise, l.total() / e_min);
    e_min = std::min(e_min, l.total());
  }
  std::printf("[stability] seed sweep (dashpot MD) at dt = %.4g (%.1f x the preset's): %lld steps, max E / E_min "
              "between wall moves %.6f\n",
              s.time.dt, s.time.dt / granular::build_scene(granular::load_preset("seed")).stability.dt,
              e.world().steps(), max_rise);
  EXPECT_EQ(e.rows().size(), 16u);
  EXPECT_LE(max_rise, 1.0 + 1e-9);

  granular::Settings d = granular::load_preset("seed");
  const granular::NuCEstimate at_default = granular::estimate_nu_c(sweep_rows(d));
  d.time.dt = 0.999 * granular::build_scene(d).stability.dt_max;
  const auto rows = sweep_rows(d);
  const granular::NuCEstimate at_bound = granular::estimate_nu_c(rows);
  std::printf("[stability] seed sweep (certified) at the bound: nu_c = %.4f (default dt: %.4f)\n", at_bound.nu_c,
              at_default.nu_c);
  EXPECT_EQ(rows.size(), 16u);
  ASSERT_TRUE(at_bound.found);
  ASSERT_TRUE(at_default.found);
  EXPECT_NEAR(at_bound.nu_c, at_default.nu_c, 0.011);
}

// Undamped, 5 10^5 steps of the nu = 0.85 state heated to a mean kinetic energy
// of 1e-3 a grain (contacts open and close: thousands of list builds), at the
// preset's dt (omega0 dt = 0.064): |E - E0| / E0 stays below 2 (omega0 dt)^2 and
// the mean energy of the last tenth is within (omega0 dt)^2 / 2 of the first's.
// bench_stability --long runs 10^7 steps (measured there: see the report).
TEST(LongRun, UndampedEnergyStaysBounded) {
  const World& relaxed = *seed_states().at_085;
  State s = relaxed.state();
  std::mt19937_64 gen(17);
  std::normal_distribution<double> g;
  for (int i = 0; i < s.n_free; ++i) s.vx[i] = g(gen), s.vy[i] = g(gen);
  double ke = 0.0;
  for (int i = 0; i < s.n_free; ++i) ke += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
  s.vx.head(s.n_free) *= std::sqrt(1e-3 * s.n_free / ke);
  s.vy.head(s.n_free) *= std::sqrt(1e-3 * s.n_free / ke);
  granular::WorldSettings ws = relaxed.settings();
  ws.law.gamma_n = 0.0;
  World w(s, relaxed.box(), ws);
  const double omega0_dt = std::sqrt(ws.law.k_n / m_ij_min_of(w)) * ws.dt;
  const double bound = omega0_dt * omega0_dt;
  const double e0 = w.ledger().total();
  const long long total = 500000, tenth = total / 10;
  double max_dev = 0.0, first = 0.0, last = 0.0;
  for (long long k = 1; k <= total; ++k) {
    w.step();
    const double e = w.ledger().total();
    max_dev = std::max(max_dev, std::abs(e - e0) / e0);
    if (k <= tenth) first += e;
    else if (k > total - tenth) last += e;
  }
  const double drift = (last - first) / tenth / e0;
  std::printf("[long] undamped, %lld steps at omega0 dt = %.3f: max |E-E0|/E0 %.3e (bound %.3e), drift of the mean "
              "%+.3e (bound %.3e), %lld list builds\n",
              total, omega0_dt, max_dev, 2.0 * bound, drift, 0.5 * bound, w.neighbours().builds());
  EXPECT_LE(max_dev, 2.0 * bound);
  EXPECT_LE(std::abs(drift), 0.5 * bound);
  EXPECT_GT(w.neighbours().builds(), 1000);
}

// Damped (gamma_n = 1): cycles of an unrelaxed 1% affine compression and the
// expansion back, 2000 steps each, 2 10^5 steps in all, at the preset's dt and at
// 0.999 x the bound. The ledger residual's change stays below beta dt of the gross
// work |W| done (the half step's first-order bound, test_energy_ledger.cpp), and
// the guard never fires.
TEST(LongRun, DampedLedgerResidualBoundedByTheWorkDone) {
  const World& relaxed = *seed_states().at_085;
  const double bound_dt = granular::stability_bound(1.0, 1.0, m_ij_min_of(relaxed));
  for (double dt : {relaxed.settings().dt, 0.999 * bound_dt}) {
    World w = relaxed;
    w.set_dt(dt);
    const double r0 = w.ledger().residual();
    double gross = 0.0, worst = 0.0;
    long long k = 0;
    for (int cycle = 0; k < 200000; ++cycle) {
      const double before = w.ledger().external_work;
      w.scale_affine(1.0, cycle % 2 == 0 ? 0.99 : 1.0 / 0.99);
      gross += std::abs(w.ledger().external_work - before);
      for (int j = 0; j < 2000; ++j, ++k) {
        ASSERT_NO_THROW(w.step()) << "step " << k;
        worst = std::max(worst, std::abs(w.ledger().residual() - r0));
      }
    }
    const double beta_dt = 0.5 * w.settings().law.gamma_n * dt;
    std::printf("[long] damped, cyclic 1%% strain, dt = %.4g: gross work %.4g, worst |residual change| / gross work "
                "%.3e (bound beta dt = %.3e)\n",
                dt, gross, worst / gross, beta_dt);
    EXPECT_GT(gross, 0.1);
    EXPECT_LE(worst, beta_dt * gross);
  }
}

}  // namespace
