// The mechanics (mechanics.hpp) of the GUI's states at rest, measured on a worker
// thread beside the engine's.
//
// Design note. measure_mechanics of a teaching-scene state (2000 grains, walls)
// takes 0.1 to 0.25 s on one core, the periodic scene's (500 grains) 0.01 to
// 0.02 s (bench_live_mechanics: FIRE's polish to 1e-7 is three quarters of it,
// the factorisation and 8 modes the rest). The engine thread looks at its
// command queue every 5 ms; a measurement between its slices would hold stepping
// and a Pause for up to fifty slices, and it cannot be cut into slices (one
// factorisation, one Lanczos run). So the engine thread copies the state at rest
// (its arrays, microseconds) into a job, and this worker measures it on a world
// of its own. Every state of a sweep gets its numbers (the plots of G against nu
// need each), but the newest first: when states come faster than it measures (a
// small packing relaxes in milliseconds, a measurement takes 0.1 s with the
// engine beside it) the older ones wait, up to kMechanicsBacklog, and are
// measured when the worker catches up, so the numbers on screen are never
// those of a state the sweep left long ago. A result is immutable and shared (shared_ptr<const>): a frame
// copies a pointer, not 2N' x K mode vectors, and no thread waits on another for
// longer than a swap. Nothing here touches the engine's world, so the sweep's
// numbers are the same with the Mechanics on or off.
#pragma once

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <memory>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "granular/mechanics.hpp"
#include "granular/settings.hpp"
#include "granular/world.hpp"

namespace granular {

// Seconds on the steady clock, the one the GUI reads too (a latency across threads).
inline double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Which state a measurement is of.
struct MechanicsRequest {
  long long serial = 0;   // counts requests of this engine
  long long step = 0;     // World::steps() of the state: the GUI compares it with the snapshot's
  double nu = 0.0;
  int direction = 1;      // the sweep's when it was recorded
  long long row = -1;     // its row in LiveStatus::rows; -1: measured on request, not a recorded row
  double rest_clock = 0;  // steady_seconds() when it came to rest (was recorded) or was asked for
};

struct LiveMechanics {
  MechanicsRequest of;
  bool ok = false;
  std::string error;      // why there are no numbers (ok false)
  Mechanics mechanics;    // with the modes' displacements (Spectrum::displacements)
  double seconds = 0;     // the measurement's wall time on the worker
  double start_clock = 0, done_clock = 0;  // steady_seconds() when the worker took it and when it finished
};

inline constexpr std::size_t kMechanicsBacklog = 64;

class MechanicsWorker {
 public:
  // `done` is called on the worker thread after each result (the engine wakes).
  explicit MechanicsWorker(std::function<void()> done = {});
  ~MechanicsWorker();  // joins, after the measurement in flight (under a second at 2000 grains)
  MechanicsWorker(const MechanicsWorker&) = delete;
  MechanicsWorker& operator=(const MechanicsWorker&) = delete;

  // Measure the world's state as it is now (copied here; the world is not kept),
  // with its masses, its contact law, and no poke. It is measured before those waiting.
  void submit(const MechanicsRequest& request, const World& world, const MechanicsOptions& options);
  // Drop what waits, and the result of what is in flight (a new scene).
  void cancel();
  // The results finished since the last call, in the order they finished.
  std::vector<std::shared_ptr<const LiveMechanics>> take();
  // The result of the newest request finished so far (null: none since the
  // last cancel), for any thread: the GUI reads it every frame, so the numbers
  // reach the screen without waiting for the next snapshot (which a slow
  // drawing asks for only every so often).
  std::shared_ptr<const LiveMechanics> latest() const;
  // Jobs waiting or being measured.
  std::size_t backlog() const;

 private:
  struct Job {
    MechanicsRequest request;
    State state;
    Box box;
    WorldSettings settings;
    MechanicsOptions options;
  };
  void loop();

  std::function<void()> done_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> waiting_;
  bool measuring_ = false;
  long long generation_ = 0;  // cancel() counts; a result of an older one is dropped
  std::vector<std::shared_ptr<const LiveMechanics>> results_;
  std::shared_ptr<const LiveMechanics> latest_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace granular
