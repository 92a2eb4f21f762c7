// The engine thread and the GUI exchange commands and frames: under load, with
// commands arriving while the engine runs, frames keep coming, settings take
// effect, bad settings pause with a message, and destruction mid-run is clean.
// The tsan preset builds this with ThreadSanitizer (README, Tests).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/mechanics.hpp"
#include "granular/presets.hpp"
#include "granular/scene_file.hpp"
#include "granular/simulation_thread.hpp"

namespace {

using namespace granular;
using namespace std::chrono_literals;

// Polls for a frame satisfying pred, requesting frames like a GUI at ~500 Hz.
template <class Pred>
const Frame* wait_for_frame(SimulationThread& sim, Pred pred, std::chrono::milliseconds limit = 20000ms) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    sim.request_frame();
    if (const Frame* f = sim.acquire(); f && pred(*f)) return f;
    std::this_thread::sleep_for(2ms);
  }
  return nullptr;
}

// A flood of commands (two a millisecond) must not starve the frames. The loop
// ends on the frames it waits for, not on a count of iterations: under a
// sanitizer on a loaded machine 300 iterations gave the engine 9 frames' time.
TEST(SimulationThread, FramesAdvanceWhileCommandsArrive) {
  SimulationThread sim(load_preset("seed"));
  long long last_serial = 0, last_steps = -1;
  int frames = 0;
  const auto end = std::chrono::steady_clock::now() + 60s;
  for (int i = 0; frames <= 20 && std::chrono::steady_clock::now() < end; ++i) {
    sim.post(command::SetParameter{"contact.gamma_n", i % 2 ? 1.0 : 1.5});
    sim.post(command::SetParameter{"protocol.relaxation_threshold", 1e-6 * (1 + i % 3)});
    sim.request_frame();
    if (const Frame* f = sim.acquire()) {
      EXPECT_GT(f->serial, last_serial);
      EXPECT_GE(f->status.steps, last_steps);
      EXPECT_EQ(f->snapshot.x.size(), f->snapshot.radius.size());
      last_serial = f->serial;
      last_steps = f->status.steps;
      ++frames;
    }
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_GT(frames, 10);
  EXPECT_GT(last_steps, 0);
}

TEST(SimulationThread, LiveSettingsTakeEffect) {
  SimulationThread sim(load_preset("seed"));
  sim.post(command::SetParameter{"contact.gamma_n", 1.25});
  sim.post(command::SetParameter{"protocol.step", 0.005});
  // The two posts may reach the engine in different slices (the engine drains
  // whatever is queued when it looks), so wait for the frame that shows both.
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) {
    return fr.status.parameter("contact.gamma_n") == 1.25 && fr.status.parameter("protocol.step") == 0.005;
  });
  ASSERT_NE(f, nullptr);
  // One truth: the running settings say the same.
  EXPECT_EQ(f->status.settings.contact.gamma_n, 1.25);
  EXPECT_EQ(f->status.settings.protocol.step, 0.005);
  EXPECT_TRUE(f->status.running);
}

TEST(SimulationThread, UnstableDtPausesWithMessageAndKeepsRunningState) {
  SimulationThread sim(load_preset("seed"));
  sim.post(command::SetParameter{"time.dt", 10.0});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) { return !fr.status.message.empty(); });
  ASSERT_NE(f, nullptr);
  EXPECT_FALSE(f->status.running);
  EXPECT_NE(f->status.message.find("time.dt = 10"), std::string::npos) << f->status.message;
  EXPECT_NE(f->status.message.find("cannot be stable"), std::string::npos) << f->status.message;
  EXPECT_LT(f->status.parameter("time.dt"), 1.0);  // the old dt stays
  sim.post(command::Play{});
  ASSERT_NE(wait_for_frame(sim, [](const Frame& fr) { return fr.status.running; }), nullptr);
}

TEST(SimulationThread, InvalidResetKeepsOldExperimentPaused) {
  SimulationThread sim(load_preset("seed"));
  Settings bad = load_preset("seed");
  bad.box.width = 1.0;  // narrower than twice the largest interaction range
  sim.post(command::Reset{bad});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) { return !fr.status.message.empty(); });
  ASSERT_NE(f, nullptr);
  EXPECT_NE(f->status.message.find("box.width"), std::string::npos) << f->status.message;
  EXPECT_EQ(f->snapshot.width, 10.0f);
}

TEST(SimulationThread, PauseStopsTimeAndSingleStepAdvancesOne) {
  SimulationThread sim(load_preset("seed"));
  sim.post(command::Pause{});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) { return !fr.status.running; });
  ASSERT_NE(f, nullptr);
  const long long steps = f->status.steps;
  sim.post(command::SingleStep{});
  f = wait_for_frame(sim, [&](const Frame& fr) { return fr.status.steps != steps; });
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->status.steps, steps + 1);
  EXPECT_FALSE(f->status.running);
}

TEST(SimulationThread, RealTimeFactorIsHeld) {
  SimulationThread sim(load_preset("seed"));
  // A pace, not a speed: the seed scene runs far faster than 20 time units a
  // second, so the engine must sleep to hold it. Read the newest frame after the
  // measured factor has had a second to settle.
  sim.post(command::SetSpeed{20.0});
  double rtf = 0;
  const auto end = std::chrono::steady_clock::now() + 1500ms;
  while (std::chrono::steady_clock::now() < end) {
    sim.request_frame();
    if (const Frame* f = sim.acquire()) rtf = f->status.real_time_factor;
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_NEAR(rtf, 20.0, 8.0);
}

// #30 item 5: FIRE steps by its own adaptive dt (up to 10 x time.dt); a pace
// counted in steps of time.dt ran the periodic scene at x250-300 when x100 was
// asked, x10-16 for x5. The world's clock (the frame's snapshot time) must
// advance at the factor asked, and the measured factor must say so.
TEST(SimulationThread, RealTimeFactorIsHeldDuringFire) {
  for (const double factor : {5.0, 100.0}) {
    SimulationThread sim(load_preset("periodic"));
    // As fast as possible past the approach to nu_start, into the FIRE relaxations.
    ASSERT_NE(wait_for_frame(sim, [](const Frame& f) { return !f.status.rows.empty(); }), nullptr);
    sim.post(command::SetSpeed{factor});
    std::this_thread::sleep_for(300ms);
    // The frame asked for now: the first one acquired after a wait is the one
    // asked for before it.
    const auto now_frame = [&] {
      wait_for_frame(sim, [](const Frame&) { return true; });
      return wait_for_frame(sim, [](const Frame&) { return true; });
    };
    const Frame* a = now_frame();
    ASSERT_NE(a, nullptr);
    const double t0 = a->snapshot.time;
    const auto w0 = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(1500ms);
    const Frame* b = now_frame();
    ASSERT_NE(b, nullptr);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    EXPECT_NEAR((b->snapshot.time - t0) / wall, factor, 0.25 * factor) << "x" << factor << ", phase " << b->status.phase;
    EXPECT_NEAR(b->status.real_time_factor, factor, 0.25 * factor) << "x" << factor;
  }
}

// #30 item 4: the lesson pauses at the first rigid state of each compression
// pass, there shows the edge of rigidity the finder bisects down to (a few
// contacts above isostatic, below the grid's state), and pauses again when the
// packing is decompressed and compressed again.
TEST(SimulationThread, LessonPausesAtTheEdgeOfRigidityInEveryCompression) {
  Settings s = load_preset("seed");
  s.protocol.nu_start = 0.80;
  SimulationThread sim(s);
  sim.post(command::Lesson{true, 0.0, true});
  for (int pass = 0; pass < 2; ++pass) {
    const Frame* f = wait_for_frame(sim, [](const Frame& f) { return f.status.edge.shown; }, 60000ms);
    ASSERT_NE(f, nullptr) << "pass " << pass;
    const LiveStatus& st = f->status;
    EXPECT_TRUE(st.paused_at_rigidity && !st.running);
    EXPECT_LT(st.edge.nu, st.rows.back().nu);
    EXPECT_GE(st.edge.nu, st.rows.back().nu - s.protocol.step);
    EXPECT_GE(st.edge.at.isostatic_excess, 0);
    EXPECT_LE(st.edge.at.isostatic_excess, st.rows.back().isostatic_excess);
    EXPECT_DOUBLE_EQ(st.nu, st.edge.nu);  // the state on screen is the edge's
    EXPECT_DOUBLE_EQ(st.jam.nu_j, st.edge.nu);
    sim.post(command::Play{});
    ASSERT_NE(wait_for_frame(sim, [](const Frame& f) { return f.status.done && f.status.direction > 0; }, 60000ms), nullptr);
    sim.post(command::Reverse{});
    ASSERT_NE(wait_for_frame(sim, [](const Frame& f) { return f.status.done && f.status.direction < 0; }, 60000ms), nullptr);
    sim.post(command::Reverse{});  // compress again: the lesson pauses at the onset again
  }
}

// The lesson's pace: each recorded state stays at least seconds_per_state.
TEST(SimulationThread, LessonHoldsEachStateForItsPace) {
  Settings s = load_preset("seed");
  s.protocol.nu_start = 0.78;
  s.protocol.nu_end = 0.82;
  SimulationThread sim(s);
  sim.post(command::Lesson{true, 0.25, false});
  std::vector<std::chrono::steady_clock::time_point> arrivals;
  std::size_t rows = 0;
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < end) {
    sim.request_frame();
    if (const Frame* f = sim.acquire()) {
      if (f->status.rows.size() > rows) rows = f->status.rows.size(), arrivals.push_back(std::chrono::steady_clock::now());
      if (f->status.done) break;
    }
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(arrivals.size(), 5u);
  for (std::size_t k = 1; k < arrivals.size(); ++k)
    EXPECT_GE(std::chrono::duration<double>(arrivals[k] - arrivals[k - 1]).count(), 0.24) << "state " << k;
}

// Every live parameter is refused by the same rules as a scene file: a bad value
// pauses with the key, the value and the fix, and changes nothing: not the
// refused parameter (shown as before) and no other setting.
TEST(SimulationThread, BadLiveValuesAreRefusedAsTheSceneFileRefusesThem) {
  for (const auto& [key, value, needle] : std::vector<std::tuple<std::string, double, std::string>>{
           {"contact.gamma_n", -1.0, "contact.gamma_n = -1"},
           {"protocol.step", 0.3, "protocol.step = 0.3"},
           {"protocol.relaxation_threshold", 0.0, "protocol.relaxation_threshold = 0"},
           {"protocol.force_tolerance", 2.0, "protocol.force_tolerance = 2"},
           {"time.dt", NAN, "time.dt = nan"},
           {"no.such", 1.0, "is not a live parameter"}}) {
    SCOPED_TRACE(key);
    SimulationThread sim(load_preset("seed"));
    const Frame* first = wait_for_frame(sim, [](const Frame&) { return true; });
    ASSERT_NE(first, nullptr);
    const double before = first->status.parameter(key);  // NaN for no.such
    const std::string settings_before = scene_to_toml(first->status.settings);
    sim.post(command::SetParameter{key, value});
    const Frame* f = wait_for_frame(sim, [](const Frame& fr) { return !fr.status.message.empty(); });
    ASSERT_NE(f, nullptr);
    EXPECT_NE(f->status.message.find(needle), std::string::npos) << f->status.message;
    EXPECT_FALSE(f->status.running);
    if (!std::isnan(before)) {
      EXPECT_EQ(f->status.parameter(key), before);
    }
    EXPECT_EQ(scene_to_toml(f->status.settings), settings_before);
  }
}

// "Find nu_J" on the packing the sweep has reached: the sweep waits, the finder
// reports its bracket as it goes and nu_J at the end.
TEST(SimulationThread, FindsTheJammingPointOfThePackingNow) {
  SimulationThread sim(load_preset("seed"));
  ASSERT_NE(wait_for_frame(sim, [](const Frame& fr) { return fr.status.rows.size() >= 3; }), nullptr);
  sim.post(command::FindJamming{1e-3});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) { return !fr.status.jam.running && !std::isnan(fr.status.jam.nu_j); });
  ASSERT_NE(f, nullptr);
  EXPECT_GT(f->status.jam.nu_j, 0.78);
  EXPECT_LT(f->status.jam.nu_j, 0.88);
  EXPECT_LE(f->status.jam.nu_j - f->status.jam.nu_unjammed, 1e-3 * (1 + 1e-9));
  EXPECT_NE(f->status.jam.result.find("nu_J = "), std::string::npos) << f->status.jam.result;
  EXPECT_EQ(f->status.jam.at_jamming.at_rest, 1);
}

// The same on a fresh scene, before Play: the packing is still at the placement's
// nu = 0.45, below the finder's window, and the probes start at its low end.
TEST(SimulationThread, FindsTheJammingPointOfAFreshScene) {
  SimulationThread sim(load_preset("seed"), /*start_running=*/false);
  sim.post(command::FindJamming{1e-3});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) {
    return !fr.status.jam.running && (!std::isnan(fr.status.jam.nu_j) || !fr.status.jam.result.empty());
  });
  ASSERT_NE(f, nullptr);
  EXPECT_NE(f->status.jam.result.find("nu_J = "), std::string::npos) << f->status.jam.result;
  EXPECT_GT(f->status.jam.nu_j, 0.78);
  EXPECT_LT(f->status.jam.nu_j, 0.88);
  EXPECT_EQ(f->status.jam.at_jamming.at_rest, 1);
}

// The Mechanics: each state at rest measured on the worker, the numbers those of
// measure_mechanics on the same state (the CLI's), and the sweep itself the same
// bit for bit as without them (the worker measures a copy).
TEST(SimulationThread, MeasuresEachStateAtRestOffTheEngineThread) {
  Settings s = load_preset("periodic");
  s.protocol.nu_start = 0.86, s.protocol.nu_end = 0.88;
  SimulationThread sim(s, /*start_running=*/false);
  sim.post(command::MeasureAtRest{true, 4});
  sim.post(command::Play{});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) {
    return fr.status.done && !fr.status.mechanics.measuring && fr.status.mechanics.history.size() == 3;
  }, 60000ms);
  ASSERT_NE(f, nullptr);
  const MechanicsStatus& ms = f->status.mechanics;
  ASSERT_TRUE(ms.latest);
  ASSERT_TRUE(ms.latest->ok) << ms.latest->error;
  // The last one is of the state the world is still in: the snapshot's step.
  EXPECT_EQ(ms.latest->of.step, f->snapshot.step);
  EXPECT_EQ(ms.latest->of.row, 2);
  EXPECT_EQ(ms.latest->mechanics.modes.eigenvalues.size(), 4u);
  EXPECT_EQ(ms.latest->mechanics.modes.displacements.cols(), 4);
  for (const MechanicsPoint& p : ms.history) {
    EXPECT_GT(p.backbone, 0);
    EXPECT_GT(p.bulk, 0.0);
    EXPECT_TRUE(std::isnan(p.wall_shear));
  }
  EXPECT_LT(ms.history[0].nu, ms.history[2].nu);

  // The same sweep with nothing measured, and measure_mechanics on its states.
  Experiment e(s);
  std::vector<Mechanics> direct;
  MechanicsOptions o;
  o.modes = 4;
  while (!e.done()) e.advance(1 << 14, [&](const Measurement&, const World& w) { direct.push_back(measure_mechanics(w, o)); });
  ASSERT_EQ(e.rows().size(), f->status.rows.size());
  for (std::size_t k = 0; k < e.rows().size(); ++k) {
    EXPECT_EQ(e.rows()[k].step, f->status.rows[k].step);
    EXPECT_EQ(e.rows()[k].potential, f->status.rows[k].potential);
    EXPECT_EQ(direct[k].moduli.bulk, ms.history[k].bulk);
    EXPECT_EQ(direct[k].moduli.shear_pure, ms.history[k].shear_pure);
    EXPECT_EQ(direct[k].lowest_eigenvalue, ms.history[k].lowest_eigenvalue);
  }
}

// Asked for by hand: a finished sweep's state is measured when the Mechanics are
// turned on; a state moved off rest is refused with the reason; walls give the
// wall stiffnesses.
TEST(SimulationThread, MeasuresTheStateNowOnlyAtRest) {
  Settings s = load_preset("seed");
  s.protocol.nu_start = 0.86, s.protocol.nu_end = 0.87;
  SimulationThread sim(s);
  ASSERT_NE(wait_for_frame(sim, [](const Frame& fr) { return fr.status.done; }, 60000ms), nullptr);
  sim.post(command::MeasureAtRest{true, 2});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) {
    return fr.status.mechanics.latest != nullptr && !fr.status.mechanics.measuring;
  });
  ASSERT_NE(f, nullptr);
  const LiveMechanics& m = *f->status.mechanics.latest;
  ASSERT_TRUE(m.ok) << m.error;
  EXPECT_EQ(m.of.step, f->snapshot.step);
  EXPECT_GT(m.mechanics.moduli.wall_normal_stiffness, 0.0);
  EXPECT_TRUE(std::isnan(m.mechanics.moduli.bulk));
  EXPECT_EQ(f->status.mechanics.history.size(), 1u);
  // The GUI's shortcut to the worker holds the same result.
  ASSERT_NE(sim.mechanics_latest(), nullptr);
  EXPECT_EQ(sim.mechanics_latest()->of.serial, m.of.serial);
  // A kick off rest (a poke held for a while), then released: not at rest now.
  sim.post(command::Poke{Poke{0, f->snapshot.x[0] + 1.0, f->snapshot.y[0], 0.5}});
  std::this_thread::sleep_for(50ms);
  sim.post(command::Poke{});
  const long long refusals = f->status.mechanics.refused_serial;
  sim.post(command::MeasureNow{});
  f = wait_for_frame(sim, [&](const Frame& fr) { return fr.status.mechanics.refused_serial > refusals; });
  ASSERT_NE(f, nullptr);
  EXPECT_NE(f->status.mechanics.refused.find("not at rest"), std::string::npos) << f->status.mechanics.refused;
}

// A reset drops what the worker was measuring of the old scene.
TEST(SimulationThread, ResetDropsTheOldScenesMechanics) {
  Settings s = load_preset("periodic");
  s.protocol.nu_start = 0.86, s.protocol.nu_end = 0.86;
  SimulationThread sim(s);
  sim.post(command::MeasureAtRest{true, 2});
  ASSERT_NE(wait_for_frame(sim, [](const Frame& fr) { return fr.status.mechanics.latest != nullptr; }, 60000ms), nullptr);
  sim.post(command::Reset{load_preset("seed")});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) {
    return fr.status.settings.name == "seed" && fr.status.rows.empty();
  });
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->status.mechanics.latest, nullptr);
  EXPECT_EQ(sim.mechanics_latest(), nullptr);
  EXPECT_TRUE(f->status.mechanics.history.empty());
  EXPECT_TRUE(f->status.mechanics.on);
}

// The destructor stops the engine inside a slice and joins: it returns within
// about a slice (kSliceSeconds, 5 ms), not when the sweep would end, whether
// nobody ever read a frame or a frame built on request waits unread.
TEST(SimulationThread, DestroyedMidRunWithoutReading) {
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(i);
    auto sim = std::make_unique<SimulationThread>(load_preset("teaching"));
    if (i % 2) {  // certainly mid-run: it has stepped, and runs on
      ASSERT_NE(wait_for_frame(*sim, [](const Frame& f) { return f.status.running && f.status.steps > 0; }), nullptr);
      sim->request_frame();
    }
    std::this_thread::sleep_for(5ms);
    const auto t0 = std::chrono::steady_clock::now();
    sim.reset();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(seconds, 5.0) << "the destructor waited far longer than a slice";
  }
}

}  // namespace
