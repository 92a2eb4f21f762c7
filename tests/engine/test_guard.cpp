// The run-time divergence guard (world.cpp): each failure mode, driven on purpose,
// is reported as Error(Divergence) within a few steps of the first bad step, and
// the message names the step, the grain and a time step to try.
//
// "First bad step" is judged here, every step and independently of the guard:
//  - nan:    a non-finite position or velocity;
//  - wall:   a free grain past a wall row's centre line;
//  - energy: E_k + E_p more than 10% above its least value since the change (no
//            work is done after the change, and the dashpots only take energy).
// The guard may fire before that (lag <= 0): its energy budget is tighter at small
// dt. Stable runs at the validated bound are in test_stability.cpp.
//
// The dense state is the seed preset's last relaxed state (nu = 0.90, Z = 4.5)
// under the seed's literal protocol (dashpot MD to the kinetic threshold, the
// dynamics the guard watches), taken with the World as the sweep left it: its ledger holds the whole sweep's
// work (0.92), ten times the energy in the packing (0.09). The guard's first form
// compared E with twice that work and let an unstable mode grow tenfold unseen
// (bench_stability: "undetected" at dt just past the bound, for thousands of steps).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/presets.hpp"
#include "granular/scene_builder.hpp"
#include "neighbour_list.hpp"
#include "walls.hpp"

namespace {

using granular::Error;
using granular::ErrorKind;
using granular::State;
using granular::World;

const World& dense_seed_world() {
  static const World w = [] {
    granular::Experiment e(granular::load_preset("seed", {"protocol.relaxation=dashpot", "protocol.rest=kinetic"}));
    std::optional<World> last;
    while (!e.done()) e.advance(100000, [&](const granular::Measurement&, const World& wr) { last.emplace(wr); });
    return *last;
  }();
  return w;
}

double pair_bound(const World& w) {  // 2 sqrt(m_ij,min / k_n)
  double lo = 0, hi = 0;
  granular::reduced_mass_range(w.state(), lo, hi);
  return 2.0 * std::sqrt(lo / w.settings().law.k_n);
}

struct Trial {
  long long detect = -1;     // steps after the change when the guard threw
  long long first_bad = -1;  // first step judged bad independently
  std::string bad_kind, message;
  long long steps_before = 0;  // the world's step count at the change
  bool crossing_on_plain_step = false;  // wall: the crossing step was no list build and no multiple of 32
};

Trial drive(World w, long long max_steps) {
  Trial r;
  r.steps_before = w.steps();
  double e_min = w.ledger().total();
  const int n = w.state().n_free;
  for (long long k = 1; k <= max_steps; ++k) {
    const long long builds = w.neighbours().builds();
    bool threw = false;
    try {
      w.step();
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Divergence);
      threw = true;
      r.detect = k;
      r.message = e.what();
    }
    if (r.first_bad < 0) {
      const State& s = w.state();
      for (int i = 0; i < n && r.bad_kind.empty(); ++i)
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(s.vx[i]) || !std::isfinite(s.vy[i]))
          r.bad_kind = "nan";
      for (int i = 0; i < n && r.bad_kind.empty(); ++i)
        if (s.y[i] < w.box().y_bottom || s.y[i] > w.box().y_top) {
          r.bad_kind = "wall";
          r.crossing_on_plain_step = w.neighbours().builds() == builds && (r.steps_before + k - 1) % 32 != 0;
        }
      if (r.bad_kind.empty() && w.ledger().total() > 1.1 * e_min + 1e-9 * (n + 1)) r.bad_kind = "energy";
      if (!r.bad_kind.empty()) r.first_bad = k;
    }
    if (threw) return r;
    e_min = std::min(e_min, w.ledger().total());
  }
  return r;
}

// The message names the step (the world's count + 1 at the throw), the time, a
// grain and a time step to try, below the current one.
void expect_names_step_grain_and_dt(const Trial& r, const World& before, const std::string& what) {
  SCOPED_TRACE(r.message);
  long long step = -1;
  double t = 0;
  int grain = -1;
  ASSERT_EQ(std::sscanf(r.message.c_str(), "step %lld (t = %lf): grain %d", &step, &t, &grain), 3);
  EXPECT_EQ(step, r.steps_before + r.detect);
  EXPECT_GE(grain, 0);
  EXPECT_LT(grain, before.state().n_free);
  EXPECT_NE(r.message.find(what), std::string::npos) << "expected \"" << what << "\"";
  const std::size_t at = r.message.find("try time.dt = ");
  ASSERT_NE(at, std::string::npos);
  const double suggested = std::atof(r.message.c_str() + at + 14);
  EXPECT_GT(suggested, 0.0);
  EXPECT_LT(suggested, before.settings().dt + 1e-300);
}

void report(const char* name, const Trial& r) {
  std::printf("[guard] %-28s first bad step %lld (%s), reported at %lld: %.160s...\n", name, r.first_bad,
              r.bad_kind.c_str(), r.detect, r.message.c_str());
}

// When the guard's first form (E > 2 (E_0 + W), W all the work since the start)
// would have fired on the same trajectory: a copy without the guard (no energy
// sums, no containment sweep), E computed here from the state each step.
long long first_form_detection(const World& changed, long long max_steps) {
  granular::WorldSettings ws = changed.settings();
  ws.ledger = false;
  ws.containment_interval = 0;
  World w(changed.state(), changed.box(), ws, changed.counters());
  const double budget = 2.0 * (changed.ledger().initial + changed.ledger().external_work);
  const double k = ws.law.k_n;
  for (long long step = 1; step <= max_steps; ++step) {
    try {
      w.step();
    } catch (const Error&) {
      return step;  // NaN
    }
    const State& s = w.state();
    double e = 0.0;
    for (int i = 0; i < s.n_free; ++i) e += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    for (const auto& c : w.contacts()) e += 0.5 * k * c.overlap * c.overlap;
    if (!(e <= budget)) return step;
  }
  return -1;
}

// dt past the bound on the dense state (its harmonic limit is 0.79 x the pair
// bound, bench_stability): 1.0 and 1.2 x the pair bound, without and with the
// dashpot. The unstable mode grows from round-off to a 10% energy error in 6 to 10
// steps; with the dashpot the ledger check reports it within a step of that;
// without it, E is allowed 1.5 E_min at this dt and the mode, saturating as its
// contacts open, takes up to 18 more steps to get there. The guard's first form
// reported these runs tens to hundreds of steps later, or not at all.
TEST(Guard, TimeStepPastTheBoundCaughtWithinFewSteps) {
  const World& base = dense_seed_world();
  const double pb = pair_bound(base);
  std::printf("[guard] dense seed state: E = %.4g, work done since the start %.4g (the first form's budget %.4g)\n",
              base.ledger().total(), base.ledger().external_work,
              2.0 * (base.ledger().initial + base.ledger().external_work));
  for (double gamma : {0.0, 1.0})
    for (double factor : {1.0, 1.2}) {
      SCOPED_TRACE("gamma_n = " + std::to_string(gamma) + ", dt = " + std::to_string(factor) + " x pair bound");
      World w = base;
      w.set_gamma(gamma);
      w.set_dt(factor * pb);
      const Trial r = drive(w, 2000);
      const long long old = first_form_detection(w, 2000);
      char name[96];
      std::snprintf(name, sizeof name, "dt %.1f x pair, gamma %.0f", factor, gamma);
      report(name, r);
      std::printf("[guard]   the first form: %s%lld\n", old < 0 ? "not within 2000 steps, " : "step ",
                  old < 0 ? 2000LL : old);
      ASSERT_GT(r.detect, 0) << "not reported within 2000 steps";
      EXPECT_LE(r.detect, 40);
      ASSERT_GT(r.first_bad, 0);
      EXPECT_LE(r.detect - r.first_bad, gamma > 0 ? 3 : 20);
      EXPECT_TRUE(old < 0 || old >= r.detect);
      expect_names_step_grain_and_dt(r, w, "runaway energy");
      EXPECT_NE(r.message.find("above this scene's stability bound"), std::string::npos);
    }
}

// gamma_n dt past the dashpot's limit (0.72 measured on dense states) at the
// scene's dt: the explicit dashpot overshoots, and the guard must report it within
// 3 steps, naming gamma_n's limit.
TEST(Guard, DashpotPastItsLimitCaughtWithinFewSteps) {
  const World& base = dense_seed_world();
  for (double gamma_dt : {1.0, 1.5}) {
    SCOPED_TRACE("gamma_n dt = " + std::to_string(gamma_dt));
    World w = base;
    w.set_gamma(gamma_dt / w.settings().dt);
    const Trial r = drive(w, 4000);
    report(("gamma_n dt " + std::to_string(gamma_dt).substr(0, 3)).c_str(), r);
    ASSERT_GT(r.detect, 0) << "not reported within 4000 steps";
    if (r.first_bad > 0) {
      EXPECT_LE(r.detect - r.first_bad, 3);
    }
    expect_names_step_grain_and_dt(r, w, "runaway energy");
    EXPECT_NE(r.message.find("or contact.gamma_n <= "), std::string::npos);
  }
}

// Just past the damped bound (dt = 0.6 x the pair bound at gamma_n = 1; the
// measured limit there is 0.55 x) the half-step dashpot and a stiff mode settle
// into a cycle: E stays level within 0.2% while the dashpot books more than E
// every few hundred steps, energy the integrator makes up. Only the ledger shows
// it: the guard reports the imbalance, the first form never did (bench_stability
// found such runs "undetected" for thousands of steps).
TEST(Guard, LedgerImbalanceCaught) {
  const World& base = dense_seed_world();
  World w = base;
  w.set_dt(0.6 * pair_bound(base));
  const Trial r = drive(w, 4000);
  const long long old = first_form_detection(w, 4000);
  report("dt 0.6 x pair, gamma 1", r);
  std::printf("[guard]   the first form: %s%lld\n", old < 0 ? "not within 4000 steps, " : "step ", old < 0 ? 4000LL : old);
  ASSERT_GT(r.detect, 0);
  EXPECT_LT(r.detect, 2000);
  EXPECT_TRUE(old < 0 || old > r.detect);
  expect_names_step_grain_and_dt(r, w, "the energy ledger does not balance");
}

// A wall jump larger than the grains can follow (0.71 mean diameters is the
// largest the dense seed state survives, bench_stability): top-layer grains end up
// past the row and escape. Reported at the very step a grain is found past it.
TEST(Guard, WallJumpCaughtAtTheCrossingStep) {
  const World& base = dense_seed_world();
  for (double jump : {0.8, 1.5}) {
    SCOPED_TRACE("jump " + std::to_string(jump));
    World w = base;
    w.move_top_wall(w.box().y_top - jump);
    const Trial r = drive(w, 4000);
    report(("wall jump " + std::to_string(jump).substr(0, 3)).c_str(), r);
    ASSERT_GT(r.detect, 0);
    EXPECT_EQ(r.bad_kind, "wall");
    EXPECT_EQ(r.detect, r.first_bad);
    expect_names_step_grain_and_dt(r, w, "went through the top wall");
    EXPECT_NE(r.message.find("the top wall moved down by"), std::string::npos);
    EXPECT_NE(r.message.find("protocol.mode = \"affine\""), std::string::npos);
  }
}

// Initial overlaps: the dense state compressed affinely by 45% without relaxing
// (0.39 is the most it survives at the scene's dt): grains are squeezed through
// the walls hundreds of steps later, between list builds and containment sweeps;
// the guard reports the crossing step itself.
TEST(Guard, OverlapsFromUnrelaxedStrainCaughtAtTheCrossingStep) {
  const World& base = dense_seed_world();
  World w = base;
  w.scale_affine(1.0, 0.55);
  const Trial r = drive(w, 8000);
  report("affine strain 0.45", r);
  ASSERT_GT(r.detect, 0);
  EXPECT_EQ(r.bad_kind, "wall");
  EXPECT_EQ(r.detect, r.first_bad);
  expect_names_step_grain_and_dt(r, w, "went through the");
}

// One grain shot at the gap between two bottom-wall particles squeezes through
// (its kinetic energy, 0.72, is eight times the springs' 0.09 at the row). Started
// at several heights, it crosses at different phases of the list builds and of
// the 32-step sweep; the guard must report every crossing on the step it happens,
// also when that step rebuilt nothing and was no multiple of 32 (the near-wall
// set).
TEST(Guard, GrainThroughTheBottomRowCaughtOnTheCrossingStep) {
  int plain = 0;
  for (int start = 0; start < 12; ++start) {
    SCOPED_TRACE("start " + std::to_string(start));
    State s;
    s.resize(1);
    s.n_free = 1;
    s.x[0] = 1.0;  // wall particles at 0.5, 1.5, ...: the gap between two
    s.y[0] = 1.2 + 0.013 * start;
    s.vy[0] = -2.0;
    s.radius[0] = 0.3;
    s.mass[0] = 0.36;
    s.inv_mass[0] = 1.0 / 0.36;
    granular::Box box;
    box.width = 10.0;
    box.y_bottom = 0.0;
    box.y_top = 5.0;
    granular::append_wall_rows(s, box, 1.0, 1.0);
    granular::WorldSettings ws;
    ws.law = granular::ContactLaw{1.0, 0.0, false};
    ws.dt = 0.01;
    World w(s, box, ws);
    const Trial r = drive(w, 2000);
    ASSERT_GT(r.detect, 0);
    EXPECT_EQ(r.bad_kind, "wall");
    EXPECT_EQ(r.detect, r.first_bad);
    expect_names_step_grain_and_dt(r, w, "went through the bottom wall");
    plain += r.crossing_on_plain_step;
  }
  std::printf("[guard] grain through the bottom row: %d of 12 crossings on a step with no list build and no "
              "containment sweep, each reported on its step\n", plain);
  EXPECT_GE(plain, 1) << "the test did not exercise the near-wall set";
}

// A NaN that enters through the step (dt = NaN) is reported on that step.
TEST(Guard, NonFiniteCaughtOnItsStep) {
  const World& base = dense_seed_world();
  World w = base;
  w.set_dt(std::nan(""));
  const Trial r = drive(w, 10);
  EXPECT_EQ(r.detect, 1);
  EXPECT_EQ(r.first_bad, 1);
  EXPECT_EQ(r.bad_kind, "nan");
  EXPECT_NE(r.message.find("non-finite"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("step " + std::to_string(base.steps() + 1) + " "), std::string::npos) << r.message;
}

// The guard only reads the state: a copy of the dense state stepped with the
// containment sweep every step ends in the same bits as with the default sweep
// (the determinism test pins the seed trajectory with the guard on).
TEST(Guard, DoesNotChangeTheTrajectory) {
  const World& base = dense_seed_world();
  granular::WorldSettings every_step = base.settings();
  every_step.containment_interval = 1;
  World c(base.state(), base.box(), every_step, base.counters());
  World d(base.state(), base.box(), base.settings(), base.counters());
  for (int k = 0; k < 3000; ++k) c.step(), d.step();
  for (int i = 0; i < c.state().size(); ++i) {
    ASSERT_EQ(c.state().x[i], d.state().x[i]);
    ASSERT_EQ(c.state().y[i], d.state().y[i]);
    ASSERT_EQ(c.state().vy[i], d.state().vy[i]);
  }
}

}  // namespace
