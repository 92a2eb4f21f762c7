// The engine thread and the GUI exchange commands and frames: under load, with
// commands arriving while the engine runs, frames keep coming, settings take
// effect, bad settings pause with a message, and destruction mid-run is clean.
// The tsan preset builds this with ThreadSanitizer (README, Tests).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "granular/presets.hpp"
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

TEST(SimulationThread, FramesAdvanceWhileCommandsArrive) {
  SimulationThread sim(load_preset("seed"));
  long long last_serial = 0, last_steps = -1;
  int frames = 0;
  for (int i = 0; i < 300; ++i) {
    sim.post(command::SetGamma{i % 2 ? 1.0 : 1.5});
    sim.post(command::SetRelaxationThreshold{1e-6 * (1 + i % 3)});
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
  sim.post(command::SetGamma{1.25});
  sim.post(command::SetCompressionStep{0.005});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) { return fr.status.gamma_n == 1.25; });
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->status.compression_step, 0.005);
  EXPECT_TRUE(f->status.running);
}

TEST(SimulationThread, UnstableDtPausesWithMessageAndKeepsRunningState) {
  SimulationThread sim(load_preset("seed"));
  sim.post(command::SetDt{10.0});
  const Frame* f = wait_for_frame(sim, [](const Frame& fr) { return !fr.status.message.empty(); });
  ASSERT_NE(f, nullptr);
  EXPECT_FALSE(f->status.running);
  EXPECT_NE(f->status.message.find("time.dt = 10"), std::string::npos) << f->status.message;
  EXPECT_LT(f->status.dt, 1.0);  // the old dt stays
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

TEST(SimulationThread, DestroyedMidRunWithoutReading) {
  for (int i = 0; i < 5; ++i) {
    SimulationThread sim(load_preset("teaching"));
    std::this_thread::sleep_for(5ms);
  }  // each destructor stops the engine inside a slice and joins
  SUCCEED();
}

}  // namespace
