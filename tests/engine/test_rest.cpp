// The rest certificate (rest.hpp) and the certified relaxation (relaxation.hpp):
// tests that fail when rest is faked (the jamming finder's are in test_jamming.cpp).
//
// - Brute force: every recorded state of certified sweeps, recounted from the
//   positions alone (every pair, no neighbour list, own rattler removal), has each
//   backbone grain's net spring force under the tolerance times the backbone's
//   mean contact force, and the certificate's numbers are the recount's.
// - A real hypostatic backbone: four disks, each touching the other three (three
//   large ones around a small one), form a 3-core with 6 contacts where rigidity
//   needs 8 (walls) or 7 (periodic): excess -2 / -1, never "rigid", never an onset.
// - The seed's literal protocol (kinetic threshold alone) records states the
//   certificate calls not at rest; certification reaches rest on the same scene.
// - Rigidity, once reached, is never lost in certified sweeps of fixed scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/fire.hpp"
#include "granular/nu_c.hpp"
#include "granular/observables.hpp"
#include "granular/presets.hpp"
#include "granular/relaxation.hpp"
#include "granular/rest.hpp"
#include "walls.hpp"

namespace {

using namespace granular;

std::optional<Error> error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  return std::nullopt;
}

struct Recount {
  int backbone = 0;
  long long backbone_contacts = 0;
  double mean_force = 0.0, max_net = 0.0, load_top = 0.0, load_bottom = 0.0;
};

// From positions and radii only: every pair (minimum image in x, and in y for a
// periodic box), spring forces k_n delta, rattlers removed one at a time until
// every kept grain has 3 or more contacts.
Recount brute_force(const World& w) {
  const State& s = w.state();
  const Box& box = w.box();
  const int n = s.n_free, total = s.size();
  const double k = w.settings().law.k_n;
  struct Pair {
    int i, j;
    double f, nx, ny;
  };
  std::vector<Pair> pairs;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < total; ++j) {
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      dx -= box.width * std::round(dx / box.width);
      if (box.periodic_y) dy -= box.height * std::round(dy / box.height);
      const double r = std::hypot(dx, dy), reach = s.radius[i] + s.radius[j];
      if (r < reach) pairs.push_back({i, j, k * (reach - r), dx / r, dy / r});
    }
  std::vector<char> gone(n, 0);
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> degree(n, 0);
    for (const Pair& p : pairs) {
      if (gone[p.i] || (p.j < n && gone[p.j])) continue;
      ++degree[p.i];
      if (p.j < n) ++degree[p.j];
    }
    for (int i = 0; i < n; ++i)
      if (!gone[i] && degree[i] < 3) gone[i] = 1, changed = true;
  }
  Recount r;
  std::vector<double> fx(n, 0.0), fy(n, 0.0);
  double sum = 0.0;
  for (const Pair& p : pairs) {
    fx[p.i] += p.f * p.nx, fy[p.i] += p.f * p.ny;
    if (p.j < n) fx[p.j] -= p.f * p.nx, fy[p.j] -= p.f * p.ny;
    else if (s.kind[p.j] == GrainKind::Top) r.load_top -= p.f * p.ny;
    else r.load_bottom += p.f * p.ny;
    if (!gone[p.i] && (p.j >= n || !gone[p.j])) ++r.backbone_contacts, sum += p.f;
  }
  for (int i = 0; i < n; ++i)
    if (!gone[i]) {
      ++r.backbone;
      r.max_net = std::max(r.max_net, std::hypot(fx[i], fy[i]));
    }
  r.mean_force = r.backbone_contacts > 0 ? sum / r.backbone_contacts : 0.0;
  return r;
}

void check_by_brute_force(const std::string& preset, const std::vector<std::string>& overrides, int* loaded) {
  Experiment e(load_preset(preset, overrides));
  const ProtocolSettings& p = e.settings().protocol;
  while (!e.done())
    e.advance(1 << 20, [&](const Measurement& m, const World& w) {
      SCOPED_TRACE(preset + " nu " + std::to_string(m.nu));
      ASSERT_EQ(m.at_rest, 1);
      const Recount r = brute_force(w);
      EXPECT_EQ(r.backbone, w.state().n_free - m.rattlers);
      if (r.backbone == 0) {
        EXPECT_TRUE(std::isnan(m.isostatic_excess));
        return;
      }
      const long long needed = w.box().periodic_y ? 2LL * (r.backbone - 1) + 1 : 2LL * r.backbone;
      EXPECT_EQ(m.isostatic_excess, static_cast<double>(r.backbone_contacts - needed));
      const double scale = std::max(r.mean_force, p.force_floor);
      EXPECT_LE(r.max_net / scale, p.force_tolerance) << "a backbone grain is not in balance";
      EXPECT_NEAR(m.force_balance_max, r.max_net / scale, 1e-9);
      if (!w.box().periodic_y) {
        EXPECT_NEAR(m.pressure_top, r.load_top / w.box().width, 1e-12);
        EXPECT_NEAR(m.pressure_bottom, r.load_bottom / w.box().width, 1e-12);
      }
      ++*loaded;
    });
}

}  // namespace

TEST(RestCertificate, CertifiedStatesRecountedByBruteForceAreInBalance) {
  int loaded = 0;
  check_by_brute_force("seed", {"protocol.nu_start=0.80", "protocol.nu_end=0.88"}, &loaded);
  check_by_brute_force("seed-gamma2", {"protocol.nu_start=0.80", "protocol.nu_end=0.88"}, &loaded);
  check_by_brute_force("periodic", {"grains.count=150", "box.width=13", "protocol.nu_end=0.86"}, &loaded);
  check_by_brute_force("seed", {"protocol.relaxation=fire", "protocol.force_tolerance=1e-5", "protocol.nu_start=0.82",
                                "protocol.nu_end=0.86"},
                       &loaded);
  EXPECT_GE(loaded, 12);
}

// Three disks of radius 1 around a small one, each touching the other three, all
// pressed together a little: every grain has 3 contacts, so none is a rattler, but
// 6 contacts hold 4 grains' 8 degrees of freedom.
TEST(RestCertificate, AHypostaticBackboneIsNotRigid) {
  for (bool periodic : {false, true}) {
    SCOPED_TRACE(periodic ? "periodic" : "walls");
    State s;
    s.resize(4);
    s.n_free = 4;
    const double big = 1.0, gap = 1e-3;  // overlap of each pair
    const double c = (2.0 * big - gap) / std::sqrt(3.0);  // centre distance of the big ones: 2 big - gap
    const double small = c - big + gap;                   // touches all three at the same overlap
    for (int k = 0; k < 3; ++k) {
      const double a = 2.0 * std::acos(-1.0) * k / 3.0;
      s.x[k] = 10.0 + c * std::cos(a), s.y[k] = 10.0 + c * std::sin(a), s.radius[k] = big;
    }
    s.x[3] = 10.0, s.y[3] = 10.0, s.radius[3] = small;
    for (int i = 0; i < 4; ++i) s.mass[i] = 1.0, s.inv_mass[i] = 1.0, s.kind[i] = GrainKind::Free;
    Box box;
    box.width = 20.0;
    if (periodic) {
      box.periodic_y = true;
      box.height = 20.0;
    } else {
      box.y_bottom = 0.0;
      box.y_top = 20.0;
      append_wall_rows(s, box, 1.0, 1.0);
    }
    WorldSettings ws;
    const World w(s, box, ws);
    const std::vector<Contact> contacts = w.contacts();
    ASSERT_EQ(contacts.size(), 6u);
    const Rattlers r = find_rattlers(w.state(), contacts);
    EXPECT_EQ(r.count, 0);
    const RestCertificate cert = certify_rest(w.state(), w.box(), contacts, r, 1.0, 0.0, RestTolerance{});
    EXPECT_EQ(cert.backbone, 4);
    EXPECT_EQ(cert.backbone_contacts, 6);
    EXPECT_EQ(cert.isostatic_excess, periodic ? -1.0 : -2.0);
    EXPECT_FALSE(cert.rigid());
    // The old rule (Z_rf >= 3) would call it rigid; the onset rule does not.
    Measurement m;
    m.nu = 0.85;
    m.z_rattler_free = r.z;
    m.isostatic_excess = cert.isostatic_excess;
    m.at_rest = 1;
    EXPECT_GE(m.z_rattler_free, 3.0);
    EXPECT_FALSE(rigid_backbone(m));
    Measurement below = m;
    below.nu = 0.84;
    below.isostatic_excess = NAN;
    EXPECT_FALSE(estimate_nu_c({below, m}).z_found);
  }
}

// The seed's literal protocol leaves the packing moving near nu_c (the issue that
// started this: wall pressures 2 - 36% apart); the certified default reaches rest.
TEST(RestCertificate, TheKineticThresholdAloneIsNotRest) {
  auto rows = [](const std::vector<std::string>& o) {
    Experiment e(load_preset("teaching", o));
    while (!e.done()) e.advance(1 << 20);
    return e.rows();
  };
  const auto literal =
      rows({"protocol.relaxation=dashpot", "protocol.rest=kinetic", "protocol.nu_start=0.83", "protocol.nu_end=0.87"});
  int not_at_rest = 0;
  double worst = 0.0;
  for (const Measurement& m : literal) {
    not_at_rest += m.at_rest == 0;
    if (std::isfinite(m.wall_pressure_mismatch)) worst = std::max(worst, m.wall_pressure_mismatch);
  }
  std::printf("[rest] teaching, seed's kinetic criterion: %d of %zu states not at rest, worst wall mismatch %.3g\n",
              not_at_rest, literal.size(), worst);
  EXPECT_GE(not_at_rest, 1);
  EXPECT_GT(worst, 1e-2);
  for (const Measurement& m : rows({"protocol.nu_start=0.83", "protocol.nu_end=0.87"})) EXPECT_EQ(m.at_rest, 1);
}

TEST(RestCertificate, RigidityIsNeverLostAfterTheOnset) {
  for (const auto& [preset, overrides] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"seed", {}},
           {"seed-gamma2", {}},
           {"seed", {"protocol.relaxation=fire"}},
           {"periodic", {"grains.count=150", "box.width=13", "protocol.nu_end=0.88"}}}) {
    SCOPED_TRACE(preset);
    Experiment e(load_preset(preset, overrides));
    while (!e.done()) e.advance(1 << 20);
    bool rigid = false;
    for (const Measurement& m : e.rows()) {
      if (rigid) {
        EXPECT_TRUE(rigid_backbone(m)) << "rigidity lost at nu " << m.nu;
      }
      rigid = rigid || rigid_backbone(m);
    }
    EXPECT_TRUE(rigid) << "the sweep never jammed";
  }
}

// A sweep relaxed by FIRE alone can run with one inertia (experiment.hpp): every
// free grain at the scene's mean free mass, every recorded state certified at
// rest; the dashpot routes, whose masses are the dynamics', refuse it by name.
TEST(RestCertificate, ASweepWithOneInertiaIsCertifiedWithEqualMasses) {
  const Settings s = load_preset("periodic", {"grains.count=150", "box.width=13", "protocol.nu_start=0.80",
                                              "protocol.nu_end=0.86"});
  ASSERT_EQ(s.protocol.relaxation, Relaxation::Fire);
  const double mean_mass = Experiment(s).world().state().mass.head(150).mean();
  ExperimentOptions one;
  one.uniform_inertia = true;
  Experiment e(s, one);
  const State& st = e.world().state();
  EXPECT_EQ(st.mass.head(st.n_free).minCoeff(), st.mass.head(st.n_free).maxCoeff());
  EXPECT_NEAR(st.mass[0], mean_mass, 1e-12);
  EXPECT_GT(e.world().settings().dt, Experiment(s).world().settings().dt) << "the step of the heavier smallest pair";
  while (!e.done()) e.advance(1 << 20);
  ASSERT_EQ(e.rows().size(), 7u);
  for (const Measurement& m : e.rows()) EXPECT_TRUE(m.at_rest) << m.nu;
  EXPECT_TRUE(rigid_backbone(e.rows().back())) << "0.86 is above the periodic box's jamming point";

  const Settings dashpot = load_preset("seed");
  const auto refused = error_of([&] { Experiment x(dashpot, one); });
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->kind(), ErrorKind::Scene);
  EXPECT_NE(std::string(refused->what()).find("protocol.relaxation"), std::string::npos) << refused->what();
}

TEST(RestSettings, ToleranceAndFloorRefuseBadValuesByName) {
  for (const char* bad : {"0", "-1e-3", "nan", "1.5", "inf"}) {
    SCOPED_TRACE(bad);
    const auto e = error_of([&] { load_preset("seed", {std::string("protocol.force_tolerance=") + bad}); });
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->kind(), ErrorKind::Scene);
    EXPECT_NE(std::string(e->what()).find("protocol.force_tolerance = "), std::string::npos) << e->what();
    EXPECT_NE(std::string(e->what()).find("protocol.rest = \"kinetic\""), std::string::npos) << e->what();
    const auto f = error_of([&] { load_preset("seed", {std::string("protocol.force_floor=") + bad}); });
    ASSERT_TRUE(f.has_value());
    EXPECT_NE(std::string(f->what()).find("protocol.force_floor = "), std::string::npos) << f->what();
  }
  EXPECT_NO_THROW(load_preset("seed", {"protocol.force_tolerance=1"}));
  const auto r = error_of([] { load_preset("seed", {"protocol.rest=maybe"}); });
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(std::string(r->what()).find("\"certified\" or \"kinetic\""), std::string::npos) << r->what();
}

// A relaxation that cannot reach rest stops with the non-convergence error naming
// nu and the residual, and records nothing for that state.
TEST(RestSettings, ARelaxationThatCannotReachRestIsNotRecorded) {
  Experiment e(load_preset("teaching", {"protocol.relaxation=dashpot", "protocol.nu_start=0.85",
                                        "protocol.nu_end=0.85", "protocol.max_relax_steps=3000"}));
  const auto err = error_of([&] {
    while (!e.done()) e.advance(1 << 20);
  });
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->kind(), ErrorKind::Relaxation);
  const std::string what = err->what();
  EXPECT_NE(what.find("at nu = 0.85"), std::string::npos) << what;
  EXPECT_NE(what.find("max |net force| / <f> = "), std::string::npos) << what;
  EXPECT_NE(what.find("not recorded"), std::string::npos) << what;
  EXPECT_TRUE(e.rows().empty());
}
