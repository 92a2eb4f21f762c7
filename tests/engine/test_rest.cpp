// The rest certificate (rest.hpp), the certified relaxation (relaxation.hpp) and
// the jamming finder (jamming.hpp): tests that fail when rest is faked.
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
// - The jamming finder from below and from above the jamming point of one packing
//   gives the same nu_J, within its tolerance; the state there is certified and
//   rigid; the window and tolerance refuse bad values by name.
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
#include "granular/jamming.hpp"
#include "granular/nu_c.hpp"
#include "granular/observables.hpp"
#include "granular/presets.hpp"
#include "granular/relaxation.hpp"
#include "granular/rest.hpp"
#include "granular/walls.hpp"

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

// ------------------------------------------------------------------ the jamming finder

namespace {

struct Found {
  double nu_j, below;
  Measurement at;
  int trials;
};

Found find(const Settings& s, const World& reference, const StabilityInfo& st, double from) {
  JamOptions o;
  o.nu_low = 0.75;
  o.nu_high = 0.90;
  o.start_nu = from;
  o.tolerance = 1e-4;
  JammingFinder f(s, st, reference, o);
  while (!f.advance(1 << 16)) {
  }
  return {f.nu_j(), f.nu_unjammed(), f.at_jamming(), static_cast<int>(f.trials().size())};
}

}  // namespace

TEST(JammingFinder, FromBelowAndFromAboveOnePackingGivesOneNuJ) {
  for (const char* preset : {"seed", "periodic"}) {
    SCOPED_TRACE(preset);
    std::vector<std::string> o = {"protocol.nu_start=0.75", "protocol.nu_end=0.75"};
    if (std::string(preset) == "periodic") o = {"grains.count=150", "box.width=13", "protocol.nu_start=0.75",
                                                "protocol.nu_end=0.75"};
    const Settings s = load_preset(preset, o);
    Experiment e(s);
    while (!e.done()) e.advance(1 << 20);
    const Found up = find(s, e.world(), e.stability(), NAN), down = find(s, e.world(), e.stability(), 0.89);
    std::printf("[jam] %s: nu_J %.6f (from below, %d trials) / %.6f (from above, %d trials); Z_rf %.3f, excess %.0f\n",
                preset, up.nu_j, up.trials, down.nu_j, down.trials, up.at.z_rattler_free, up.at.isostatic_excess);
    EXPECT_NEAR(up.nu_j, down.nu_j, 1e-4);
    for (const Found& f : {up, down}) {
      EXPECT_LE(f.nu_j - f.below, 1e-4 * (1 + 1e-9));
      EXPECT_GT(f.nu_j, f.below);
      EXPECT_EQ(f.at.at_rest, 1);
      EXPECT_TRUE(rigid_backbone(f.at));
      EXPECT_GT(f.nu_j, 0.78);
      EXPECT_LT(f.nu_j, 0.88);
    }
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

// After the probes the search only decompresses: every trial lies below the
// least nu found jammed so far and starts from that jammed state, so nu_J is
// where the packing found jammed loses rigidity (jamming.hpp, Decompression).
// From that state given as R (from_jammed) the search skips the probes and
// gives the same nu_J, state and trials after them.
TEST(JammingFinder, AfterTheProbesEveryTrialDecompressesTheNewestJammedState) {
  const Settings s = load_preset("periodic", {"grains.count=150", "box.width=13", "protocol.nu_start=0.75",
                                              "protocol.nu_end=0.75"});
  Experiment e(s);
  while (!e.done()) e.advance(1 << 20);
  JamOptions o;
  o.nu_low = 0.75, o.nu_high = 0.90;
  JammingFinder probed(s, e.stability(), e.world(), o);
  while (!probed.advance(1 << 16)) {
  }
  const std::vector<JamTrial>& t = probed.trials();
  std::size_t first_jammed = 0;
  while (first_jammed < t.size() && !t[first_jammed].jammed) ++first_jammed;
  ASSERT_LT(first_jammed + 2, t.size()) << "probes up to a jammed grid point, then a search below it";
  double least = t[first_jammed].nu;
  for (std::size_t k = first_jammed + 1; k < t.size(); ++k) {
    EXPECT_LT(t[k].nu, least) << "trial " << k << " is not below the least jammed nu";
    if (t[k].jammed) least = t[k].nu;
  }
  EXPECT_EQ(probed.nu_j(), least);
  EXPECT_LE(probed.nu_j() - probed.nu_unjammed(), o.tolerance * (1 + 1e-9));

  // The same search from the first jammed probe's state, which the probes reach
  // from R: compress R to that nu and relax it as the finder's trial does.
  Settings fire = s;
  fire.protocol.relaxation = Relaxation::Fire;
  UniformInertia u = with_uniform_inertia(e.world());
  World jammed = u.world;
  const State& st = jammed.state();
  compress_affinely_to(jammed, t[first_jammed].nu, std::acos(-1.0) * st.radius.head(st.n_free).square().sum());
  Relaxer r(fire.protocol, u.stability, jammed.settings());
  r.restart(jammed, fire.protocol);
  for (long long k = 1; !r.step(jammed, fire.protocol, k); ++k) ASSERT_LT(k, fire.protocol.max_relax_steps);
  JamOptions from = o;
  from.from_jammed = true;
  JammingFinder direct(s, u.stability, jammed, from);
  while (!direct.advance(1 << 16)) {
  }
  ASSERT_EQ(direct.trials().size(), t.size() - first_jammed - 1);
  for (std::size_t k = 0; k < direct.trials().size(); ++k) {
    EXPECT_EQ(direct.trials()[k].nu, t[first_jammed + 1 + k].nu) << k;
    EXPECT_EQ(direct.trials()[k].steps, t[first_jammed + 1 + k].steps) << k;
  }
  EXPECT_EQ(direct.nu_j(), probed.nu_j());
  EXPECT_TRUE((direct.jammed_state().state().x == probed.jammed_state().state().x).all());

  // An unjammed state is refused, by name.
  const auto refused = error_of([&] { JammingFinder f(s, e.stability(), e.world(), from); });
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->kind(), ErrorKind::Scene);
  EXPECT_NE(std::string(refused->what()).find("the state to decompress (nu = 0.75) is not jammed"), std::string::npos)
      << refused->what();
}

// A second thread running trials ahead changes nothing: the same trials, the same
// nu_J, the same state there bit for bit, the steps counted as one thread's. From
// below (the probing ahead goes up) and from above (it goes down; the bisection
// ahead follows the jammed branch), in small slices as the GUI drives it.
TEST(JammingFinder, TrialsAheadOnASecondThreadGiveTheOneThreadSearch) {
  const Settings s = load_preset("seed", {"protocol.nu_start=0.75", "protocol.nu_end=0.75"});
  Experiment e(s);
  while (!e.done()) e.advance(1 << 20);
  for (double from : {static_cast<double>(NAN), 0.89}) {
    SCOPED_TRACE(from);
    auto search = [&](int threads, long long slice) {
      JamOptions o;
      o.nu_low = 0.75, o.nu_high = 0.90, o.start_nu = from, o.threads = threads;
      auto f = std::make_unique<JammingFinder>(s, e.stability(), e.world(), o);
      while (!f->advance(slice)) {
      }
      return f;
    };
    const auto one = search(1, 1 << 16), two = search(2, 777);
    ASSERT_EQ(one->trials().size(), two->trials().size());
    for (std::size_t k = 0; k < one->trials().size(); ++k) {
      EXPECT_EQ(one->trials()[k].nu, two->trials()[k].nu) << k;
      EXPECT_EQ(one->trials()[k].steps, two->trials()[k].steps) << k;
      EXPECT_EQ(one->trials()[k].jammed, two->trials()[k].jammed) << k;
    }
    EXPECT_EQ(one->nu_j(), two->nu_j());
    EXPECT_EQ(one->steps(), two->steps());
    EXPECT_TRUE((one->jammed_state().state().x == two->jammed_state().state().x).all());
    EXPECT_TRUE((one->jammed_state().state().y == two->jammed_state().state().y).all());
    EXPECT_EQ(one->discarded_steps(), 0);
    std::printf("[jam ahead] from %.2f: %zu trials, %lld steps, %lld steps ahead not taken\n", from,
                two->trials().size(), two->steps(), two->discarded_steps());
  }
}

// A trial that cannot reach rest stops the search with the one-thread search's
// error, whichever thread ran it; one ahead that the search never takes raises nothing.
TEST(JammingFinder, TrialsAheadRaiseTheOneThreadSearchsError) {
  const Settings s = load_preset("seed", {"protocol.nu_start=0.75", "protocol.nu_end=0.75"});
  Experiment e(s);
  while (!e.done()) e.advance(1 << 20);
  Settings tight = s;
  tight.protocol.max_relax_steps = 2500;  // enough far from nu_J, too few near it
  auto error_with = [&](int threads) {
    JamOptions o;
    o.nu_low = 0.75, o.nu_high = 0.90, o.threads = threads;
    return error_of([&] {
      JammingFinder f(tight, e.stability(), e.world(), o);
      while (!f.advance(1000)) {
      }
    });
  };
  const auto one = error_with(1), two = error_with(2);
  ASSERT_TRUE(one.has_value());
  ASSERT_TRUE(two.has_value());
  EXPECT_EQ(one->kind(), ErrorKind::Relaxation);
  EXPECT_EQ(std::string(one->what()), std::string(two->what()));
  EXPECT_NE(std::string(two->what()).find("protocol.max_relax_steps = 2500 reached at nu = "), std::string::npos)
      << two->what();
}

TEST(JammingFinder, RefusesBadOptionsByName) {
  struct Bad {
    std::function<void(JamOptions&)> set;
    const char* needle;
  };
  const Bad cases[] = {
      {[](JamOptions& o) { o.tolerance = 0; }, "--tolerance 0"},
      {[](JamOptions& o) { o.tolerance = -1e-4; }, "--tolerance -0.0001"},
      {[](JamOptions& o) { o.tolerance = NAN; }, "--tolerance nan"},
      {[](JamOptions& o) { o.nu_low = o.nu_high = 0.8; }, "the window is empty"},
      {[](JamOptions& o) { o.nu_low = 0.9, o.nu_high = 0.8; }, "the window is inverted"},
      {[](JamOptions& o) { o.nu_high = 1.2; }, "the high end must be a packing fraction"},
      {[](JamOptions& o) { o.start_nu = 0.95; }, "--from 0.95: must lie in the window"},
      {[](JamOptions& o) { o.threads = 0; }, "--threads 0"},
      {[](JamOptions& o) { o.threads = 3; }, "--threads 3: the finder runs 1 trial at a time, or 2"},
  };
  for (const Bad& b : cases) {
    JamOptions o;
    o.nu_low = 0.75, o.nu_high = 0.9;
    b.set(o);
    const auto p = o.validate();
    ASSERT_FALSE(p.empty()) << b.needle;
    bool found = false;
    for (const auto& line : p) found = found || line.find(b.needle) != std::string::npos;
    EXPECT_TRUE(found) << b.needle << " not in: " << p[0];
  }
  JamOptions ok;
  ok.nu_low = 0.75, ok.nu_high = 0.9;
  EXPECT_TRUE(ok.validate().empty());
}

TEST(JammingFinder, SaysWhichEndOfTheWindowToMove) {
  // A packing jammed at nu = 0.88 cannot be decompressed below its jamming point
  // inside [0.87, 0.89]; one at 0.75 does not jam inside [0.75, 0.77].
  const Settings dense = load_preset("seed", {"protocol.nu_start=0.88", "protocol.nu_end=0.88"});
  Experiment e(dense);
  while (!e.done()) e.advance(1 << 20);
  JamOptions o;
  o.nu_low = 0.87, o.nu_high = 0.89;
  const auto high = error_of([&] {
    JammingFinder f(dense, e.stability(), e.world(), o);
    while (!f.advance(1 << 16)) {
    }
  });
  ASSERT_TRUE(high.has_value());
  EXPECT_EQ(high->kind(), ErrorKind::Scene);
  EXPECT_NE(std::string(high->what()).find("still jammed at nu = 0.87"), std::string::npos) << high->what();
  EXPECT_NE(std::string(high->what()).find("lower --window's low end"), std::string::npos) << high->what();

  const Settings loose = load_preset("seed", {"protocol.nu_start=0.75", "protocol.nu_end=0.75"});
  Experiment l(loose);
  while (!l.done()) l.advance(1 << 20);
  o.nu_low = 0.75, o.nu_high = 0.77;
  const auto low = error_of([&] {
    JammingFinder f(loose, l.stability(), l.world(), o);
    while (!f.advance(1 << 16)) {
    }
  });
  ASSERT_TRUE(low.has_value());
  EXPECT_NE(std::string(low->what()).find("raise --window's high end"), std::string::npos) << low->what();
  // A start outside the window.
  o.nu_low = 0.80, o.nu_high = 0.85;
  const auto outside = error_of([&] { JammingFinder f(loose, l.stability(), l.world(), o); });
  ASSERT_TRUE(outside.has_value());
  EXPECT_NE(std::string(outside->what()).find("outside the window"), std::string::npos) << outside->what();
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
