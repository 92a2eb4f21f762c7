// FIRE as the protocol's relaxation (fire.hpp; protocol.relaxation = "fire").
//
// What is checked:
//  - the parameters: FIRE 2.0's defaults, every bad value refused naming its
//    key (FireParameters::validate, Settings::validate, the scene file, --set, the
//    FireRelaxation constructor), and a dt_max at or above the stability bound
//    capped with a warning;
//  - the key: "dashpot-fire" is the default, "dashpot" and "fire" one key away, all
//    round-trip;
//  - the same landscape: from one relaxed packing, compressed by 0.001 in nu, FIRE
//    and the dashpot MD (threshold 1e-12) end in the same minimum: E_p to 1e-6,
//    the wall pressure to 1e-3 (relative), the same rattler-free Z;
//  - force balance: FIRE's certified states have wall pressures top = bottom =
//    virial sigma_yy and meet the force tolerance;
//  - short sweeps around nu_c, seed and teaching presets, FIRE from every
//    compression against the dashpot-prepared default ("dashpot-fire"), both
//    certified: nu_c, and Z_rattler_free and P at the densest state, agree within
//    the error stated below;
//  - the energy ledger: FIRE's velocity moves are booked into E_diss (exactly) and
//    the residual stays the integrator's error;
//  - determinism, slicing, the approach (never FIRE's), and resume from a
//    checkpoint bit for bit, also mid-minimisation.
//
// The error allowed for sweeps. A minimiser quenches: it zeroes the velocities at
// every uphill step, so no kinetic energy is left to compact the packing while it
// relaxes, and the jamming density depends on the preparation (e.g. Chaudhuri,
// Berthier & Sastry, PRL 104, 165701, 2010): FIRE's nu_c sits below the dashpot's
// by a few grid steps, by a seed-dependent amount, and the dashpot's own
// under-relaxation at a kinetic threshold moves its nu_c too. So a single sweep is
// held to |d nu_c| <= 0.03 (three grid steps), and, far enough above both nu_c,
// to |d Z_rattler_free| <= 0.3 and |d P| / P <= 0.35 (P grows as a (nu - nu_c),
// so a shift of nu_c by 0.01 moves P at nu_c + 0.05 by 20%). The same-start test
// above is the sharp one; the README's run-time-against-error table gives the
// measured gap over seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "granular/checkpoint.hpp"
#include "granular/configuration.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/fire.hpp"
#include "granular/jamming.hpp"
#include "granular/nu_c.hpp"
#include "granular/observables.hpp"
#include "granular/presets.hpp"
#include "granular/relaxation.hpp"
#include "granular/scene_file.hpp"
#include "granular/stability.hpp"

namespace {

using namespace granular;
namespace fs = std::filesystem;

std::vector<Measurement> sweep(const Settings& s, long long slice = 1 << 20) {
  Experiment e(s);
  while (!e.done()) e.advance(slice);
  return e.rows();
}

long long total_relax_steps(const std::vector<Measurement>& rows) {
  long long n = 0;
  for (const auto& r : rows) n += r.relax_steps;
  return n;
}

double wall_pressure(const Measurement& m) { return 0.5 * (m.pressure_top + m.pressure_bottom); }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_rows_identical(const std::vector<Measurement>& a, const std::vector<Measurement>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(a[i].step, b[i].step);
    EXPECT_EQ(a[i].relax_steps, b[i].relax_steps);
    EXPECT_EQ(a[i].contacts, b[i].contacts);
    EXPECT_TRUE(same_bits(a[i].time, b[i].time));
    EXPECT_TRUE(same_bits(a[i].z, b[i].z));
    EXPECT_TRUE(same_bits(a[i].potential, b[i].potential));
    EXPECT_TRUE(same_bits(a[i].kinetic, b[i].kinetic));
    EXPECT_TRUE(same_bits(a[i].pressure_top, b[i].pressure_top));
    EXPECT_TRUE(same_bits(a[i].dissipated, b[i].dissipated));
    EXPECT_TRUE(same_bits(a[i].ledger_residual, b[i].ledger_residual));
  }
}

std::optional<Error> error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "did not throw";
  return std::nullopt;
}

bool mentions(const std::vector<std::string>& problems, const std::string& needle) {
  for (const auto& p : problems)
    if (p.find(needle) != std::string::npos) return true;
  return false;
}

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("granular_fire_" + std::string(info->name()) + "_" +
                                         std::to_string(std::random_device{}()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

}  // namespace

// ------------------------------------------------------------------ parameters and key

TEST(FireParameters, DefaultsAreFire2AndTheSeedRelaxesByItsDashpotsFirst) {
  const FireParameters p;
  EXPECT_EQ(p.n_min, 20);
  EXPECT_EQ(p.f_inc, 1.1);
  EXPECT_EQ(p.f_dec, 0.5);
  EXPECT_EQ(p.alpha_start, 0.25);
  EXPECT_EQ(p.f_alpha, 0.99);
  EXPECT_EQ(p.dt_max_factor, 10.0);
  EXPECT_EQ(p.dt_min_factor, 0.02);
  EXPECT_TRUE(p.validate().empty());
  EXPECT_EQ(Settings{}.protocol.relaxation, Relaxation::DashpotFire);
  for (const char* name : {"seed", "seed-gamma1", "seed-gamma2"})
    EXPECT_EQ(load_preset(name).protocol.relaxation, Relaxation::DashpotFire) << name;
  Experiment e(load_preset("seed", {"protocol.relaxation=dashpot"}));
  EXPECT_EQ(e.fire(), nullptr);
  Experiment f(load_preset("seed"));
  ASSERT_NE(f.fire(), nullptr);
}

TEST(FireParameters, EveryBadValueIsRefusedNamingItsKey) {
  struct Bad {
    const char* key;
    std::function<void(FireParameters&)> set;
    const char* value;
  };
  const Bad cases[] = {
      {"n_min", [](FireParameters& p) { p.n_min = -1; }, "-1"},
      {"f_inc", [](FireParameters& p) { p.f_inc = 1.0; }, "1"},
      {"f_inc", [](FireParameters& p) { p.f_inc = 2.5; }, "2.5"},
      {"f_inc", [](FireParameters& p) { p.f_inc = NAN; }, "nan"},
      {"f_dec", [](FireParameters& p) { p.f_dec = 0.0; }, "0"},
      {"f_dec", [](FireParameters& p) { p.f_dec = 1.0; }, "1"},
      {"alpha_start", [](FireParameters& p) { p.alpha_start = 0.0; }, "0"},
      {"alpha_start", [](FireParameters& p) { p.alpha_start = 1.0; }, "1"},
      {"f_alpha", [](FireParameters& p) { p.f_alpha = 0.0; }, "0"},
      {"f_alpha", [](FireParameters& p) { p.f_alpha = 1.01; }, "1.01"},
      {"dt_max_factor", [](FireParameters& p) { p.dt_max_factor = 0.5; }, "0.5"},
      {"dt_max_factor", [](FireParameters& p) { p.dt_max_factor = INFINITY; }, "inf"},
      {"dt_min_factor", [](FireParameters& p) { p.dt_min_factor = 0.0; }, "0"},
      {"dt_min_factor", [](FireParameters& p) { p.dt_min_factor = 1.5; }, "1.5"},
      {"dt_min_factor", [](FireParameters& p) { p.dt_min_factor = NAN; }, "nan"},
  };
  for (const Bad& b : cases) {
    SCOPED_TRACE(std::string(b.key) + " = " + b.value);
    FireParameters p;
    b.set(p);
    const std::string needle = std::string("protocol.fire.") + b.key + " = " + b.value;
    const auto problems = p.validate();
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].find(needle), std::string::npos) << problems[0];
    EXPECT_NE(problems[0].find("must be"), std::string::npos) << problems[0];
    // Through the settings, and refused by the constructor.
    Settings s;
    s.protocol.fire = p;
    EXPECT_TRUE(mentions(s.validate(), needle));
    const auto e = error_of([&] { FireRelaxation f(p, 0.02); });
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->kind(), ErrorKind::Scene);
    EXPECT_NE(std::string(e->what()).find(needle), std::string::npos) << e->what();
  }
  // Allowed edges: n_min = 0, f_alpha = 1 (constant mixing), dt_max_factor = 1.
  FireParameters edge;
  edge.n_min = 0;
  edge.f_alpha = 1.0;
  edge.dt_max_factor = 1.0;
  EXPECT_TRUE(edge.validate().empty());
  // A step FIRE cannot start from.
  for (double dt : {0.0, -0.01, double(NAN)}) {
    const auto e = error_of([&] { FireRelaxation f(FireParameters{}, dt); });
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->kind(), ErrorKind::Scene);
  }
}

TEST(FireScene, KeysParseOverrideAndRoundTrip) {
  const Settings s = parse_scene(
      "[protocol]\nrelaxation = \"fire\"\n[protocol.fire]\nn_min = 7\nf_inc = 1.2\nf_dec = 0.4\n"
      "alpha_start = 0.2\nf_alpha = 0.95\ndt_max_factor = 8\ndt_min_factor = 0.05\n",
      "fire.toml");
  EXPECT_EQ(s.protocol.relaxation, Relaxation::Fire);
  EXPECT_EQ(s.protocol.fire.n_min, 7);
  EXPECT_EQ(s.protocol.fire.f_inc, 1.2);
  EXPECT_EQ(s.protocol.fire.f_dec, 0.4);
  EXPECT_EQ(s.protocol.fire.alpha_start, 0.2);
  EXPECT_EQ(s.protocol.fire.f_alpha, 0.95);
  EXPECT_EQ(s.protocol.fire.dt_max_factor, 8.0);
  EXPECT_EQ(s.protocol.fire.dt_min_factor, 0.05);
  const std::string text = scene_to_toml(s);
  EXPECT_NE(text.find("relaxation = \"fire\""), std::string::npos) << text;
  EXPECT_NE(text.find("[protocol.fire]"), std::string::npos) << text;
  const Settings back = parse_scene(text, "back.toml");
  EXPECT_EQ(back.protocol.relaxation, Relaxation::Fire);
  EXPECT_EQ(back.protocol.fire.n_min, 7);
  EXPECT_EQ(back.protocol.fire.dt_min_factor, 0.05);
  EXPECT_EQ(scene_to_toml(back), text);
  // Defaults are written and read back.
  EXPECT_EQ(parse_scene(scene_to_toml(Settings{}), "d.toml").protocol.relaxation, Relaxation::DashpotFire);
  // The key FIRE's force criterion had is retired, with what replaced it.
  const auto retired = error_of([] { parse_scene("[protocol.fire]\nforce_tolerance = 1e-7\n", "old.toml"); });
  ASSERT_TRUE(retired.has_value());
  EXPECT_NE(std::string(retired->what()).find("replaced by protocol.force_tolerance"), std::string::npos)
      << retired->what();

  EXPECT_EQ(load_preset("seed", {"protocol.relaxation=fire"}).protocol.relaxation, Relaxation::Fire);
  EXPECT_EQ(load_preset("seed", {"protocol.fire.f_inc=1.05"}).protocol.fire.f_inc, 1.05);

  const auto unknown = error_of([] { parse_scene("[protocol]\nrelaxation = \"fir\"\n", "bad.toml"); });
  ASSERT_TRUE(unknown.has_value());
  EXPECT_EQ(unknown->kind(), ErrorKind::Scene);
  EXPECT_NE(std::string(unknown->what()).find("\"dashpot\", \"fire\" or \"dashpot-fire\""), std::string::npos)
      << unknown->what();
  const auto bad = error_of([] { load_preset("seed", {"protocol.fire.f_dec=2"}); });
  ASSERT_TRUE(bad.has_value());
  EXPECT_NE(std::string(bad->what()).find("protocol.fire.f_dec = 2"), std::string::npos) << bad->what();
  const auto typo = error_of([] { parse_scene("[protocol.fire]\nf_inc2 = 1.1\n", "typo.toml"); });
  ASSERT_TRUE(typo.has_value());
  EXPECT_NE(std::string(typo->what()).find("did you mean protocol.fire.f_inc"), std::string::npos) << typo->what();
}

TEST(FireScene, DtMaxAtTheStabilityBoundIsCappedWithAWarning) {
  // Seed preset: dt = t_col/50 of the smallest pair; the stability bound without
  // the dashpot (stability.hpp) is 12.5 dt, under 2/omega0 = 31 dt of one pair:
  // dt_max_factor = 40 is past both. FIRE's step is derived, so it is capped and
  // the scene still runs.
  Experiment capped(load_preset("seed", {"protocol.relaxation=fire", "protocol.fire.dt_max_factor=40"}));
  ASSERT_NE(capped.fire(), nullptr);
  const double bound = stability_bound(capped.world().settings().law.k_n, 0.0, capped.stability().m_ij_min);
  EXPECT_LT(capped.fire()->dt_max(), bound);
  EXPECT_GT(capped.fire()->dt_max(), 0.99 * bound);
  bool warned = false;
  for (const auto& w : capped.warnings())
    warned = warned || (w.find("protocol.fire.dt_max_factor = 40") != std::string::npos &&
                        w.find("stability bound") != std::string::npos);
  EXPECT_TRUE(warned);
  // The dashpot alone never uses it, and says nothing; 12 is below the bound.
  Experiment dashpot(load_preset("seed", {"protocol.relaxation=dashpot", "protocol.fire.dt_max_factor=40"}));
  EXPECT_TRUE(dashpot.warnings().empty());
  Experiment ok(load_preset("seed", {"protocol.relaxation=fire", "protocol.fire.dt_max_factor=12"}));
  ASSERT_NE(ok.fire(), nullptr);
  EXPECT_DOUBLE_EQ(ok.fire()->dt_max(), 12.0 * ok.world().settings().dt);
  EXPECT_TRUE(ok.warnings().empty());
}

// ------------------------------------------------------------------ the world's hooks

// v <- a v + b F / m, the kinetic energy it removes booked as dissipated: the
// residual does not move; the mass-weighted FIRE mixing never raises E_k.
TEST(FireWorld, VelocityMovesAreBookedAsDissipation) {
  Experiment e(load_preset("seed", {"protocol.nu_end=0.86"}));
  while (!e.done()) e.advance(1 << 20);
  World& w = e.world();
  for (int k = 0; k < 50; ++k) w.step();  // a state with forces and velocities
  const double residual = w.ledger().residual(), e_k = w.kinetic_energy();
  ASSERT_GT(e_k, 0.0);
  const State& s = w.state();
  const int n = s.n_free;
  for (double alpha : {0.1, 0.5, 0.9}) {
    // Bitzek's F2 in mass-weighted coordinates, as FireRelaxation::update does it.
    const double u = std::sqrt((s.mass.head(n) * (s.vx.head(n).square() + s.vy.head(n).square())).sum());
    const double g = std::sqrt((s.inv_mass.head(n) * (s.fx.head(n).square() + s.fy.head(n).square())).sum());
    const double before = w.kinetic_energy(), diss = w.ledger().dissipated;
    w.blend_velocities(1.0 - alpha, alpha * u / g);
    EXPECT_LE(w.kinetic_energy(), before * (1.0 + 1e-12)) << "mixing raised E_k at alpha " << alpha;
    EXPECT_NEAR(w.ledger().dissipated - diss, before - w.kinetic_energy(), 1e-15 + 1e-12 * before);
  }
  w.blend_velocities(0.0, 0.0);
  EXPECT_EQ(w.kinetic_energy(), 0.0);
  EXPECT_TRUE((w.state().vx.head(n) == 0.0).all());
  EXPECT_NEAR(w.ledger().residual(), residual, 1e-14 * (1.0 + std::abs(e_k)));

  // The suspended dashpot: forces of the springs alone; settings() unchanged.
  w.set_dashpot_suspended(true);
  for (int k = 0; k < 20; ++k) w.step(0.5 * w.settings().dt);
  EXPECT_EQ(w.settings().law.gamma_n, 1.0);
  const double diss = w.ledger().dissipated;
  for (int k = 0; k < 20; ++k) w.step();
  EXPECT_EQ(w.ledger().dissipated, diss) << "a suspended dashpot dissipated";
  w.set_dashpot_suspended(false);
}

// ------------------------------------------------------------------ the same landscape

// One relaxed packing (FIRE, threshold 1e-14, at nu = 0.86), compressed affinely to
// 0.861, relaxed both ways to 1e-12: the same minimum.
TEST(Fire, FromOneStartFireAndTheDashpotFindTheSameMinimum) {
  TempDir dir;
  const std::string start = dir.file("start.csv");
  {
    Experiment e(load_preset("seed", {"protocol.nu_end=0.86", "protocol.relaxation=fire",
                                      "protocol.relaxation_threshold=1e-14"}));
    while (!e.done()) e.advance(1 << 20);
    write_configuration(start, e.world().state());
  }
  auto relax = [&](const char* how) {
    const Settings s = load_preset(
        "seed", {"grains.initial_configuration=" + start, "protocol.nu_start=0.861", "protocol.nu_end=0.861",
                 std::string("protocol.relaxation=") + how, "protocol.relaxation_threshold=1e-12",
                 "protocol.max_relax_steps=20000000"});
    const auto rows = sweep(s);
    EXPECT_EQ(rows.size(), 1u);
    return rows.back();
  };
  const Measurement d = relax("dashpot"), f = relax("fire");
  std::printf("[fire] same start, nu 0.861: E_p %.9g / %.9g, P %.6e / %.6e, Z_rf %.4f / %.4f, steps %lld / %lld\n",
              d.potential, f.potential, wall_pressure(d), wall_pressure(f), d.z_rattler_free, f.z_rattler_free,
              d.relax_steps, f.relax_steps);
  EXPECT_NEAR(f.nu, d.nu, 1e-12);
  EXPECT_NEAR(f.potential / d.potential, 1.0, 1e-6);
  EXPECT_NEAR(wall_pressure(f) / wall_pressure(d), 1.0, 1e-3);
  EXPECT_NEAR(f.stress_yy / d.stress_yy, 1.0, 1e-3);
  EXPECT_EQ(f.rattlers, d.rattlers);
  EXPECT_DOUBLE_EQ(f.z_rattler_free, d.z_rattler_free);
  EXPECT_LT(f.relax_steps * 20, d.relax_steps) << "FIRE should need far fewer steps";
}

// FIRE's inertia (fire.hpp): a minimiser's masses are a device. From one start,
// FIRE with the model's masses and FIRE with every grain at the mean mass reach
// the same minimum of E_p; one inertia for all takes fewer steps. The copy keeps
// dt / t_col of the smallest pair, and with_model_inertia gives the model back.
TEST(FireInertia, OneInertiaForAllReachesTheModelsMinimumInFewerSteps) {
  Experiment e(load_preset("seed", {"protocol.nu_end=0.86", "protocol.relaxation=fire",
                                    "protocol.relaxation_threshold=1e-14"}));
  while (!e.done()) e.advance(1 << 20);
  const World& model = e.world();
  const State& ms = model.state();
  const int n = ms.n_free;
  ASSERT_GT(ms.mass.head(n).maxCoeff() / ms.mass.head(n).minCoeff(), 5.0) << "the test needs unequal masses";

  UniformInertia u = with_uniform_inertia(model);
  const State& us = u.world.state();
  const double mean = ms.mass.head(n).mean();
  EXPECT_TRUE((us.mass.head(n) == mean).all());
  EXPECT_TRUE((us.inv_mass.head(n) == 1.0 / mean).all());
  EXPECT_TRUE((us.mass.tail(ms.size() - n) == ms.mass.tail(ms.size() - n)).all()) << "walls keep their mass";
  EXPECT_TRUE((us.vx == 0.0).all() && (us.vy == 0.0).all());
  EXPECT_TRUE((us.x == ms.x).all() && (us.y == ms.y).all());
  EXPECT_GT(u.stability.m_ij_min, e.stability().m_ij_min);
  EXPECT_NEAR(u.world.settings().dt / std::sqrt(u.stability.m_ij_min),
              model.settings().dt / std::sqrt(e.stability().m_ij_min), 1e-12);
  EXPECT_NEAR(u.stability.dt, u.world.settings().dt, 0.0);

  ProtocolSettings p = e.settings().protocol;
  p.relaxation = Relaxation::Fire;
  p.rest = RestCriterion::Certified;
  p.relaxation_threshold = 1e-14;
  p.force_tolerance = 1e-6;
  const double free_area = std::acos(-1.0) * ms.radius.head(n).square().sum();
  auto relax = [&](World w, const StabilityInfo& st, long long& steps) {
    compress_affinely_to(w, 0.861, free_area);
    Relaxer r(p, st, w.settings());
    r.restart(w, p);
    for (steps = 1; !r.step(w, p, steps); ++steps) {
      if (steps > 5000000) {
        ADD_FAILURE() << "no rest in 5e6 steps";
        break;
      }
    }
    return measure(w, e.settings().box.bulk_margin, rest_tolerance(p));
  };
  long long steps_model = 0, steps_uniform = 0;
  const Measurement a = relax(model, e.stability(), steps_model);
  const Measurement b = relax(u.world, u.stability, steps_uniform);
  std::printf("[fire] nu 0.861, model masses / one inertia: E_p %.9g / %.9g, P %.6e / %.6e, Z_rf %.4f / %.4f, "
              "steps %lld / %lld\n",
              a.potential, b.potential, wall_pressure(a), wall_pressure(b), a.z_rattler_free, b.z_rattler_free,
              steps_model, steps_uniform);
  EXPECT_EQ(a.at_rest, 1);
  EXPECT_EQ(b.at_rest, 1);
  EXPECT_NEAR(b.potential / a.potential, 1.0, 1e-6);
  EXPECT_NEAR(wall_pressure(b) / wall_pressure(a), 1.0, 1e-4);
  EXPECT_EQ(b.rattlers, a.rattlers);
  EXPECT_DOUBLE_EQ(b.z_rattler_free, a.z_rattler_free);
  EXPECT_LT(steps_uniform, steps_model);

  const World back = with_model_inertia(u.world, model);
  EXPECT_TRUE((back.state().mass == ms.mass).all());
  EXPECT_TRUE((back.state().inv_mass == ms.inv_mass).all());
  EXPECT_EQ(back.settings().dt, model.settings().dt);
  EXPECT_TRUE((back.state().x == us.x).all());
}

// FIRE's certified states are force-balanced: wall pressures top and bottom and
// the virial agree, and every backbone grain meets the tolerance. With the
// seed's kinetic criterion instead, FIRE is never called relaxed right after a
// velocity reset (which zeroes the kinetic energy).
TEST(Fire, CertifiedStatesAreForceBalanced) {
  const Settings s = load_preset("seed", {"protocol.relaxation=fire", "protocol.force_tolerance=1e-4"});
  Experiment e(s);
  int checked = 0;
  while (!e.done()) {
    e.advance(1 << 20, [&](const Measurement& m, const World&) {
      SCOPED_TRACE("nu " + std::to_string(m.nu));
      EXPECT_EQ(m.at_rest, 1);
      EXPECT_LE(m.force_balance_max, 1e-4);
      EXPECT_LE(m.kinetic / e.world().state().n_free, s.protocol.relaxation_threshold);
      const double p = wall_pressure(m);
      if (p > 1e-3) {
        EXPECT_NEAR(m.pressure_top / m.pressure_bottom, 1.0, 1e-4);
        EXPECT_NEAR(m.stress_yy / p, 1.0, 1e-4);
        ++checked;
      }
    });
  }
  EXPECT_GE(checked, 4);

  Experiment k(load_preset("seed", {"protocol.relaxation=fire", "protocol.rest=kinetic"}));
  const double t_col_heaviest = k.stability().t_col_heaviest;
  while (!k.done())
    k.advance(1 << 20, [&](const Measurement&, const World&) {
      ASSERT_NE(k.fire(), nullptr);
      EXPECT_GE(k.fire()->time_since_reset(), t_col_heaviest) << "called relaxed right after a velocity reset";
    });
}

// ------------------------------------------------------------------ sweeps around nu_c

namespace {

struct Comparison {
  NuCEstimate dashpot, fire;
  Measurement d_last, f_last;
  long long d_steps = 0, f_steps = 0;
};

// The dashpot-prepared sweep ("dashpot-fire": the seed's dynamics, FIRE only for
// the last approach to rest) against FIRE from every compression.
Comparison compare_sweeps(const std::string& preset, const std::vector<std::string>& overrides) {
  Comparison c;
  std::vector<std::string> d = overrides, f = overrides;
  d.push_back("protocol.relaxation=dashpot-fire");
  f.push_back("protocol.relaxation=fire");
  const auto rd = sweep(load_preset(preset, d)), rf = sweep(load_preset(preset, f));
  c.dashpot = estimate_nu_c(rd);
  c.fire = estimate_nu_c(rf);
  c.d_last = rd.back();
  c.f_last = rf.back();
  c.d_steps = total_relax_steps(rd);
  c.f_steps = total_relax_steps(rf);
  std::printf("[fire] %s: nu_c %.4f (dashpot) / %.4f (fire); at nu %.3f Z_rf %.3f / %.3f, P %.4e / %.4e; "
              "relaxation steps %lld / %lld\n",
              preset.c_str(), c.dashpot.nu_c, c.fire.nu_c, c.d_last.nu, c.d_last.z_rattler_free,
              c.f_last.z_rattler_free, wall_pressure(c.d_last), wall_pressure(c.f_last), c.d_steps, c.f_steps);
  return c;
}

void expect_agreement(const Comparison& c) {
  ASSERT_TRUE(c.dashpot.found) << c.dashpot.summary;
  ASSERT_TRUE(c.fire.found) << c.fire.summary;
  EXPECT_LE(std::abs(c.fire.nu_c - c.dashpot.nu_c), 0.03);
  // The densest state is above both nu_c by at least 0.03.
  ASSERT_GE(c.d_last.nu, std::max(c.dashpot.nu_c, c.fire.nu_c) + 0.03);
  EXPECT_NEAR(c.f_last.nu, c.d_last.nu, 1e-12);
  EXPECT_LE(std::abs(c.f_last.z_rattler_free - c.d_last.z_rattler_free), 0.3);
  EXPECT_LE(std::abs(wall_pressure(c.f_last) / wall_pressure(c.d_last) - 1.0), 0.35);
}

}  // namespace

TEST(Fire, SeedSweepAroundNuCAgreesWithTheDashpot) {
  expect_agreement(compare_sweeps("seed", {"protocol.nu_start=0.80", "protocol.nu_end=0.88"}));
}

TEST(Fire, TeachingSweepAroundNuCAgreesWithTheDashpot) {
  expect_agreement(compare_sweeps("teaching", {"protocol.nu_start=0.82", "protocol.nu_end=0.88"}));
}

// ------------------------------------------------------------------ ledger, determinism

TEST(Fire, LedgerBooksTheVelocityMovesAndTheResidualStaysSmall) {
  const auto rows = sweep(load_preset("seed", {"protocol.relaxation=fire"}));
  double worst = 0.0, last_diss = -1.0;
  for (const Measurement& m : rows) {
    worst = std::max(worst, std::abs(m.ledger_residual) / m.external_work);
    EXPECT_GE(m.dissipated, last_diss) << "E_diss fell at nu " << m.nu;
    last_diss = m.dissipated;
  }
  std::printf("[fire] seed sweep: worst |residual| / W_ext = %.2e\n", worst);
  // The dashpot's half step measures 3.7e-3 here (test_energy_ledger.cpp). Without
  // the booking the residual would be about E_diss itself, of the order of W_ext.
  EXPECT_LT(worst, 5e-3);
  EXPECT_GT(rows.back().dissipated, 0.5 * rows.back().external_work);
}

TEST(Fire, DeterministicAndIndependentOfSlicing) {
  const Settings s = load_preset("seed", {"protocol.relaxation=fire"});
  const auto a = sweep(s), b = sweep(s), c = sweep(s, 7);
  expect_rows_identical(a, b);
  expect_rows_identical(a, c);
}

// The approach to nu_start is the seed's (dashpot MD, affine): FIRE starts on the
// same state, bit for bit, when the first measured relaxation begins.
TEST(Fire, TheApproachIsNotFires) {
  Experiment d(load_preset("seed")), f(load_preset("seed", {"protocol.relaxation=fire"}));
  auto to_first_relaxation = [](Experiment& e) {
    while (e.protocol_state().grid_index < 0) e.advance(1);
  };
  to_first_relaxation(d);
  to_first_relaxation(f);
  EXPECT_EQ(d.world().steps(), f.world().steps());
  const State &a = d.world().state(), &b = f.world().state();
  EXPECT_TRUE((a.x == b.x).all() && (a.y == b.y).all() && (a.vx == b.vx).all() && (a.vy == b.vy).all());
}

// A checkpoint resumes bit for bit wherever it was taken: right after a
// compression, in the middle of FIRE's minimisation (its dt, mixing and counters
// are saved), and during the dashpot phase of "dashpot-fire".
TEST(Fire, ResumesFromACheckpointBitForBit) {
  for (const char* how : {"fire", "dashpot-fire"}) {
    SCOPED_TRACE(how);
    const Settings s = load_preset("seed", {std::string("protocol.relaxation=") + how});
    const auto straight = sweep(s);
    OutputSettings out;
    for (long long at : {0LL, 40LL, 700LL}) {
      SCOPED_TRACE("relax step " + std::to_string(at));
      Experiment e(s);
      while (!(e.protocol_state().grid_index == 9 && e.protocol_state().relax_steps == at)) e.advance(1);
      auto resumed = resume(parse_checkpoint(serialize_checkpoint(make_checkpoint(e, out)), "mem"));
      while (!resumed->done()) resumed->advance(1 << 20);
      expect_rows_identical(resumed->rows(), straight);
    }
  }
}
