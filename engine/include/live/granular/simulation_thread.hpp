// The engine on its own thread, for the GUI (after MuJoCo's simulate).
//
// Design note. Commands go in through a queue; snapshots come out through a
// triple buffer. The GUI thread takes the lock only to push a command or to swap
// a buffer index, so neither side ever waits on the other for longer than that.
// A snapshot is built only when the reader asked for one since the last build
// (request_snapshot), so a minimised window costs the engine nothing. Any engine
// error (divergence, relaxation failure, an invalid setting) pauses the thread
// and is reported in Status::message; the thread never dies of it. The stop flag
// is the only atomic besides the "wanted" and "mechanics ready" flags. The
// mechanics of states at rest (MeasureAtRest) are measured on a worker beside the
// engine (live_mechanics.hpp says why), and reach the frame as a shared result.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <cmath>
#include <string>
#include <string_view>
#include <thread>
#include <variant>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/jamming.hpp"
#include "granular/live_mechanics.hpp"
#include "granular/live_parameters.hpp"
#include "granular/settings.hpp"
#include "granular/snapshot.hpp"

namespace granular {

namespace command {
struct Play {};
struct Pause {};
struct SingleStep {};                  // one MD step, then pause
struct Reset { Settings settings; };   // rebuild the experiment (new scene, N, W, seed...)
struct SetParameter {                  // a live parameter by its scene key (live_parameters.hpp)
  std::string key;
  double value = 0.0;
};
struct SetSpeed { double real_time_factor; };  // simulated time per wall second; <= 0: as fast as possible
struct FindJamming { double tolerance = 1e-3; };  // the jamming finder on the packing now (jamming.hpp)
struct CancelJamming {};
struct Reverse {};                     // decompress from here (or compress again): Experiment::reverse
struct Extend { double nu_end; };      // continue a sweep up to this nu: Experiment::extend
// A spring from a grain to a point (World's Poke): while held, the world steps
// as plain MD even when the sweep is paused or done; `Poke{}` releases it.
struct Poke { granular::Poke poke; };
// The lesson's protocol (the GUI's lesson mode). Pause by itself at the first
// state at rest of each compression pass whose backbone is rigid; with `edge`,
// find there the edge of rigidity (the jamming finder, down from that state to
// its nu_J) and show that state until Play; and hold every other recorded state
// on screen for `seconds_per_state` of wall time before moving on (0: no hold),
// so that a sweep that relaxes a state in 0.2 s keeps a pace a class can follow.
struct Lesson {
  bool on = false;
  double seconds_per_state = 0.0;
  bool edge = true;
};
// The state now as files other tools read (save_frame_files): BASE.xyz, .vtp,
// .dump and the configuration BASE.csv; LiveStatus::saved says where, or why not.
struct SaveFrame { std::string base; };
// Measure the mechanics (moduli, the lowest `modes` modes) of each state at rest
// the sweep records from now on, and of the state now if it is one; off: none.
struct MeasureAtRest {
  bool on = true;
  int modes = 8;
};
// Measure the state now: the last recorded one if the world is still in it, or
// a paused state that certifies at rest; refused with the reason otherwise
// (MechanicsStatus::refused).
struct MeasureNow {};
}  // namespace command

using Command = std::variant<command::Play, command::Pause, command::SingleStep, command::Reset,
                             command::SetParameter, command::SetSpeed, command::FindJamming,
                             command::CancelJamming, command::Reverse, command::Extend, command::Poke,
                             command::Lesson, command::SaveFrame, command::MeasureAtRest,
                             command::MeasureNow>;

// The jamming finder running on a copy of the packing, while the sweep waits.
struct JamStatus {
  bool running = false;
  double nu_unjammed = NAN, nu_jammed = NAN, trial_nu = NAN;
  int trials = 0;
  double nu_j = NAN;     // the last result (NaN: none yet)
  Measurement at_jamming;  // the certified state there
  std::string result;    // one line, or why it stopped
};

// One measured state at rest, for the plots of G and B against nu.
struct MechanicsPoint {
  long long row = 0;  // in LiveStatus::rows
  double nu = 0.0;
  int direction = 1;
  long long backbone = 0;
  double bulk = NAN, shear_simple = NAN, shear_pure = NAN;        // periodic
  double wall_normal = NAN, wall_shear = NAN;                     // walls
  double lowest_eigenvalue = NAN, participation = NAN;            // of mode 0
  long long negative_modes = 0;
};

// The Mechanics as the frame carries them.
struct MechanicsStatus {
  bool on = false;        // each state at rest is measured
  int modes = 8;
  bool measuring = false; // a request waits or is in flight
  std::size_t waiting = 0;   // requests waiting or in flight
  MechanicsRequest pending;  // the newest request (while measuring)
  std::shared_ptr<const LiveMechanics> latest;  // of the newest state measured, shared with the worker
  std::vector<MechanicsPoint> history;  // one per recorded state measured, in the rows' order
  std::string refused;       // why the last request was not measured
  long long refused_serial = 0;  // counts refusals
};

// The lesson's edge of rigidity (command::Lesson::edge): the state at nu_J the
// finder reaches from the sweep's first rigid state, shown while the lesson holds.
struct EdgeStatus {
  bool finding = false;  // the finder runs
  bool shown = false;    // the snapshot is of the state at nu_J, not the sweep's
  double nu_rigid = NAN;  // the sweep's first rigid state, where the search began
  double nu = NAN, nu_loose = NAN;  // nu_J, and the loosest trial above it found loose
  Measurement at;        // the state at nu_J
  std::string result;    // one line; or why there is no edge
};

// What the GUI shows besides the picture: copied with each snapshot.
struct LiveStatus {
  bool running = false;
  bool done = false;
  std::string message;           // why the engine paused (empty if by the user)
  double steps_per_second = 0;   // measured
  // Measured over the last second: simulated time per wall second. The clock is
  // the world's, which FIRE advances by its own adaptive step (up to
  // dt_max_factor x time.dt): during FIRE it is a minimiser's clock, not
  // physical time, and the pace holds on it all the same.
  double real_time_factor = 0;
  double target_real_time_factor = 0;
  bool pulling = false;          // a held grain is pulled while the sweep waits: plain MD runs
  double target_nu = 0, nu = 0, mean_kinetic_energy = 0;
  std::string phase;             // what the engine does now: "approach", "dashpot MD", "FIRE", "done"
  int direction = 1;             // the sweep's: +1 compressing, -1 decompressing
  granular::Poke poke;           // the held grain, if any
  double poke_force = 0;         // |F| of its spring
  long long steps = 0;
  Settings settings;                  // the running settings, live changes included
  std::vector<LiveValue> parameters;  // each live parameter's value and range now
  StepProfile profile;
  EnergyLedger ledger;
  std::vector<Measurement> rows;            // every relaxed state so far
  std::vector<std::pair<double, double>> kinetic_history;  // (time, mean E_k), decimated
  std::vector<std::string> warnings;
  JamStatus jam;
  bool paused_at_rigidity = false;  // the lesson's pause at the onset is on now
  double pace_hold_left = 0;        // the lesson holds the state recorded last this many seconds more
  EdgeStatus edge;
  std::string saved;                // what the last SaveFrame wrote, or why it could not
  long long saved_serial = 0;       // counts SaveFrame commands answered
  MechanicsStatus mechanics;

  // The value of a live parameter by key (NaN when there is none).
  double parameter(std::string_view key) const;
};

struct Frame {
  Snapshot snapshot;
  LiveStatus status;
  long long serial = 0;  // increases with each published frame
};

class SimulationThread {
 public:
  explicit SimulationThread(const Settings& settings, bool start_running = true);
  ~SimulationThread();  // stops the thread and joins; safe mid-step
  SimulationThread(const SimulationThread&) = delete;
  SimulationThread& operator=(const SimulationThread&) = delete;

  void post(Command c);
  // Ask for a frame; the engine builds one at its next slice boundary.
  void request_frame() { wanted_.store(true, std::memory_order_release); }
  // The newest published frame if one arrived since the last call, else nullptr.
  // The pointer stays valid until the next call of acquire() on this thread.
  const Frame* acquire();
  // The newest mechanics result, straight from the worker (live_mechanics.hpp):
  // a pointer copy under the worker's lock, for the GUI thread.
  std::shared_ptr<const LiveMechanics> mechanics_latest() const { return worker_.latest(); }

 private:
  void loop();
  void apply(const Command& c);
  void publish();
  void fail(const std::string& message);
  void advance_jamming(long long steps);
  void arm_lesson();
  void start_edge();
  void advance_edge(long long steps);
  void clear_edge();
  // The world on screen: the lesson's edge of rigidity while shown, else the sweep's.
  World& shown_world() { return edge_world_ ? *edge_world_ : experiment_->world(); }
  void run_slice(long long& slice, double& measured_sps);
  void sample_clock(std::chrono::steady_clock::time_point now, double sim);
  // The mechanics of the world's state now, on the worker (row: its recorded row, or -1).
  void request_mechanics(const World& w, long long row, double nu, int direction);
  void measure_now(bool asked);
  void collect_mechanics();

  // Engine-thread state.
  std::unique_ptr<Experiment> experiment_;
  std::unique_ptr<JammingFinder> jam_;
  LiveStatus status_;
  command::Lesson lesson_;
  bool rigidity_seen_ = false;  // in this compression pass
  enum class Hold { None, Rigidity, Pace } hold_ = Hold::None;  // why the experiment holds
  std::chrono::steady_clock::time_point hold_until_;
  std::unique_ptr<JammingFinder> edge_finder_;
  std::unique_ptr<World> edge_world_;
  long long edge_slice_ = 64;
  long long edge_steps_ = 0;  // the edge world's step count when found (at rest until it moves)
  // The pace of a real-time factor: the world's clock may run to sim0 + factor x
  // (wall - wall0); `paced_` false restarts the origin (after a pause, a hold, a
  // new factor or scene).
  bool paced_ = false;
  std::chrono::steady_clock::time_point pace_wall0_;
  double pace_sim0_ = 0;
  std::deque<std::pair<std::chrono::steady_clock::time_point, double>> clock_samples_;  // (wall, sim), the last second
  double kinetic_sample_time_ = 0;

  // Exchange.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Command> queue_;
  Frame buffers_[3];
  int back_ = 0, middle_ = 1, front_ = 2;
  bool fresh_ = false;
  long long serial_ = 0;
  std::atomic<bool> wanted_{true};
  std::atomic<bool> stop_{false};
  std::atomic<bool> mechanics_ready_{false};  // the worker has a result: the engine wakes
  long long mechanics_serial_ = 0;
  // After the exchange it signals through, before the engine thread that feeds it.
  MechanicsWorker worker_{[this] {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      mechanics_ready_.store(true, std::memory_order_release);
    }
    wake_.notify_all();
  }};
  std::thread thread_;
};

}  // namespace granular
