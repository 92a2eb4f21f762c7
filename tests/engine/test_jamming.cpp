// The jamming finder (jamming.hpp): from below and from above the jamming point
// of one packing it gives the same nu_J, within its tolerance, and the state there
// is certified and rigid; after the probes it only decompresses; trials run ahead
// on a second thread change nothing; the window, the tolerance and the threads
// refuse bad values by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/jamming.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"
#include "granular/relaxation.hpp"
#include "granular/rest.hpp"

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
