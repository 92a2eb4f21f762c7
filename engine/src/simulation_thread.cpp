#include "granular/simulation_thread.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "granular/error.hpp"
#include "granular/nu_c.hpp"
#include "granular/relaxation.hpp"
#include "granular/rest.hpp"
#include "granular/scene_builder.hpp"
#include "granular/trajectory.hpp"

namespace granular {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSliceSeconds = 0.005;   // engine work between looks at the queue
constexpr std::size_t kHistoryCap = 4000;  // kinetic-energy samples kept for the plot
// The largest packing the Mechanics measure by themselves: 2000 grains take
// 0.1-0.25 s (live_mechanics.hpp), 10^4 about 2 s; 10^5 would hold the worker
// (and a quit, which waits for it) for a minute. Beyond it: granular moduli.
constexpr int kMechanicsGrains = 20000;

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;


}  // namespace

SimulationThread::SimulationThread(const Settings& settings, bool start_running) {
  try {
    experiment_ = std::make_unique<Experiment>(settings);
    status_.warnings = experiment_->warnings();
    status_.running = start_running;
  } catch (const Error& e) {
    fail(e.what());
  }
  thread_ = std::thread(&SimulationThread::loop, this);
}

SimulationThread::~SimulationThread() {
  stop_.store(true, std::memory_order_release);
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SimulationThread::post(Command c) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(c));
  }
  wake_.notify_one();
}

const Frame* SimulationThread::acquire() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fresh_) return nullptr;
  std::swap(front_, middle_);
  fresh_ = false;
  return &buffers_[front_];
}

double LiveStatus::parameter(std::string_view key) const {
  for (const LiveValue& v : parameters)
    if (v.parameter && key == v.parameter->key) return v.value;
  return NAN;
}

void SimulationThread::fail(const std::string& message) {
  status_.running = false;
  status_.message = message + "\nThe simulation is paused. Change the setting named above, or press Reset.";
}

void SimulationThread::apply(const Command& c) {
  std::visit(
      Overloaded{
          [&](const command::Play&) {
            if (experiment_ && !experiment_->done())
              status_.running = true, status_.message.clear(), status_.paused_at_rigidity = false;
          },
          [&](const command::Pause&) { status_.running = false; },
          [&](const command::SingleStep&) {
            status_.running = false;
            if (!experiment_ || experiment_->done()) return;
            try {
              for (auto& m : experiment_->advance(1)) (void)m;
            } catch (const Error& e) {
              fail(e.what());
            }
          },
          [&](const command::Reset& r) {
            try {
              auto fresh = std::make_unique<Experiment>(r.settings);
              experiment_ = std::move(fresh);
              rigidity_seen_ = false;
              arm_rigidity_pause();
              jam_.reset();
              status_.jam = JamStatus{};
              status_.warnings = experiment_->warnings();
              status_.message.clear();
              status_.kinetic_history.clear();
              kinetic_sample_time_ = 0;
              worker_.cancel();  // a result of the old scene would describe nothing on screen
              const bool on = status_.mechanics.on;
              const int modes = status_.mechanics.modes;
              status_.mechanics = MechanicsStatus{};
              status_.mechanics.on = on, status_.mechanics.modes = modes;
            } catch (const Error& e) {
              fail(e.what());  // the old experiment stays, paused
            }
          },
          [&](const command::SetParameter& p) {
            if (!experiment_) return;
            try {
              experiment_->set_parameter(p.key, p.value);  // validated as a scene file is
            } catch (const Error& e) {
              fail(std::string(e.what()) + " (refused; the old value stays)");
            }
          },
          [&](const command::FindJamming& f) {
            if (!experiment_) return;
            try {
              JamOptions o;
              o.tolerance = f.tolerance;
              o.nu_low = 0.5;
              o.nu_high = 0.95;
              o.step = experiment_->settings().protocol.step_unit == StepUnit::PackingFraction
                           ? experiment_->settings().protocol.step
                           : 0.01;
              // A packing still looser than the window (a fresh scene, before Play):
              // the probes start at the window's low end, compressed from it.
              if (experiment_->nu() < o.nu_low) o.start_nu = o.nu_low;
              jam_ = std::make_unique<JammingFinder>(experiment_->settings(), experiment_->stability(),
                                                     experiment_->world(), o);
              status_.jam = JamStatus{};
              status_.jam.running = true;
            } catch (const Error& e) {
              status_.jam.result = e.what();
            }
          },
          [&](const command::Reverse&) {
            if (!experiment_) return;
            try {
              experiment_->reverse();
              status_.running = true, status_.message.clear();
            } catch (const Error& e) {
              fail(e.what());
            }
          },
          [&](const command::Extend& x) {
            if (!experiment_) return;
            try {
              experiment_->extend(x.nu_end);
              status_.running = true, status_.message.clear();
            } catch (const Error& e) {
              fail(e.what());
            }
          },
          [&](const command::Poke& p) {
            if (!experiment_) return;
            try {
              experiment_->set_poke(p.poke);
            } catch (const Error& e) {
              fail(e.what());
            }
          },
          [&](const command::PauseAtRigidity& p) {
            pause_at_rigidity_ = p.on;
            arm_rigidity_pause();
          },
          [&](const command::CancelJamming&) {
            if (jam_) status_.jam.result = "jamming finder cancelled";
            jam_.reset();
            status_.jam.running = false;
          },
          [&](const command::SetSpeed& s) { status_.target_real_time_factor = s.real_time_factor; },
          [&](const command::MeasureAtRest& m) {
            const bool was_on = status_.mechanics.on;
            status_.mechanics.on = m.on;
            status_.mechanics.modes = std::max(1, m.modes);
            if (m.on && !was_on) measure_now(false);  // the state now, if at rest
          },
          [&](const command::MeasureNow&) { measure_now(true); },
          [&](const command::SaveFrame& s) {
            ++status_.saved_serial;
            if (!experiment_) return void(status_.saved = "no scene to save");
            const World& w = experiment_->world();
            // At rest when the world is still in the last recorded state.
            const bool relaxed = !experiment_->rows().empty() && experiment_->rows().back().step == w.steps();
            try {
              const std::vector<std::string> files = save_frame_files(make_trajectory_frame(w, relaxed), s.base);
              status_.saved = "frame of step " + std::to_string(w.steps()) + " saved: " + files.front();
              for (std::size_t i = 1; i < files.size(); ++i) status_.saved += ", " + files[i];
            } catch (const Error& e) {
              status_.saved = std::string("could not save the frame: ") + e.what();
            }
          },
      },
      c);
}

void SimulationThread::request_mechanics(const World& w, long long row, double nu, int direction) {
  MechanicsStatus& ms = status_.mechanics;
  if (w.state().n_free > kMechanicsGrains) {
    ms.refused = fmt::format("{} grains: the Mechanics measure packings of up to {} grains here (about 2 s at 10^4); "
                             "granular moduli measures larger ones from the command line",
                             w.state().n_free, kMechanicsGrains);
    ++ms.refused_serial;
    return;
  }
  MechanicsRequest r;
  r.serial = ++mechanics_serial_;
  r.step = w.steps();
  r.nu = nu;
  r.direction = direction;
  r.row = row;
  r.rest_clock = steady_seconds();
  MechanicsOptions o;
  o.modes = ms.modes;
  o.force_floor = experiment_->settings().protocol.force_floor;
  o.mode_vectors = true;
  worker_.submit(r, w, o);
  ms.measuring = true;
  ms.waiting = worker_.backlog();
  ms.pending = r;
}

// The state now, when it is one at rest: the recorded one the world is still in
// (a finished sweep, the lesson's hold, a pause right after a record), or a
// paused state that certifies at rest. `asked`: the user's Measure, which says
// why not; turning the Mechanics on measures only a recorded state.
void SimulationThread::measure_now(bool asked) {
  MechanicsStatus& ms = status_.mechanics;
  auto refuse = [&](std::string why) {
    if (!asked) return;
    ms.refused = std::move(why);
    ++ms.refused_serial;
  };
  if (!experiment_) return refuse("no scene");
  const World& w = experiment_->world();
  if (w.poke().active()) return refuse("a grain is held: let go of it, and measure when the packing is at rest again");
  const auto& rows = experiment_->rows();
  if (!rows.empty() && rows.back().step == w.steps()) {
    const Measurement& m = rows.back();
    const bool have = (ms.latest && ms.latest->of.step == w.steps()) || (ms.measuring && ms.pending.step == w.steps());
    if (!have) request_mechanics(w, m.index, m.nu, static_cast<int>(m.direction));
    return;
  }
  if (!asked) return;  // turned on: only a recorded state is measured unasked
  if (status_.running) return refuse("running: each state is measured as it comes to rest");
  const RestCertificate c = Relaxer::certify(w, experiment_->settings().protocol);
  if (!c.at_rest)
    return refuse("the state now is not at rest (" + describe_residual(c, rest_tolerance(experiment_->settings().protocol)) +
                  "): moduli describe a state at mechanical equilibrium. Press Play: each state is measured as it "
                  "comes to rest");
  request_mechanics(w, -1, experiment_->nu(), experiment_->direction());
}

void SimulationThread::collect_mechanics() {
  MechanicsStatus& ms = status_.mechanics;
  for (std::shared_ptr<const LiveMechanics>& r : worker_.take()) {
    if (r->ok && r->of.row >= 0) {
      const Mechanics& m = r->mechanics;
      MechanicsPoint p;
      p.row = r->of.row;
      p.nu = r->of.nu;
      p.direction = r->of.direction;
      p.backbone = m.moduli.backbone;
      p.bulk = m.moduli.bulk, p.shear_simple = m.moduli.shear_simple, p.shear_pure = m.moduli.shear_pure;
      p.wall_normal = m.moduli.wall_normal_stiffness, p.wall_shear = m.moduli.wall_shear_stiffness;
      p.lowest_eigenvalue = m.lowest_eigenvalue;
      p.participation = m.modes.participation.empty() ? NAN : m.modes.participation.front();
      p.negative_modes = m.negative_modes;
      // Newest first on the worker: an older row may finish after a newer one.
      const auto at = std::upper_bound(ms.history.begin(), ms.history.end(), p.row,
                                       [](long long row, const MechanicsPoint& q) { return row < q.row; });
      ms.history.insert(at, p);
    }
    if (!ms.latest || r->of.serial > ms.latest->of.serial) ms.latest = std::move(r);
  }
  ms.waiting = worker_.backlog();
  ms.measuring = ms.waiting > 0;
}

void SimulationThread::publish() {
  Frame& f = buffers_[back_];
  if (experiment_) {
    const World& w = experiment_->world();
    f.snapshot = make_snapshot(w, SnapshotOptions{true, true});
    status_.done = experiment_->done();
    status_.nu = experiment_->nu();
    status_.target_nu = experiment_->settings().protocol.step_unit == StepUnit::PackingFraction
                            ? experiment_->nu_of_grid(experiment_->protocol_state().grid_index)
                            : experiment_->nu();
    status_.mean_kinetic_energy = w.mean_kinetic_energy();
    status_.settings = experiment_->settings();
    status_.parameters = live_values(LiveContext{experiment_->settings(), experiment_->stability(), w.settings().dt});
    status_.direction = experiment_->direction();
    status_.poke = w.poke();
    status_.poke_force = w.poke_force();
    status_.phase = experiment_->done()          ? "done"
                    : experiment_->approaching() ? "approach to nu_start"
                    : experiment_->relaxer().phase() == RelaxPhase::Fire ? "FIRE"
                                                                         : "dashpot MD";
    status_.steps = w.steps();
    status_.profile = w.profile();
    status_.ledger = w.ledger();
    status_.rows = experiment_->rows();
  }
  f.status = status_;
  std::lock_guard<std::mutex> lock(mutex_);
  f.serial = ++serial_;
  std::swap(back_, middle_);
  fresh_ = true;
}

void SimulationThread::arm_rigidity_pause() {
  if (!experiment_) return;
  if (!pause_at_rigidity_) return experiment_->stop_after({});
  experiment_->stop_after([this](const Measurement& m) {
    if (rigidity_seen_ || m.direction < 0 || !m.at_rest || !rigid_backbone(m)) return false;
    return rigidity_seen_ = true;
  });
}

void SimulationThread::advance_jamming(long long steps) {
  JamStatus& j = status_.jam;
  try {
    const bool finished = jam_->advance(steps);
    j.nu_unjammed = jam_->nu_unjammed();
    j.nu_jammed = jam_->nu_jammed();
    j.trial_nu = jam_->trial_nu();
    j.trials = static_cast<int>(jam_->trials().size());
    if (!finished) return;
    j.nu_j = jam_->nu_j();
    j.at_jamming = jam_->at_jamming();
    j.result = fmt::format("nu_J = {:.5f} (not jammed at {:.5f}): Z_rf = {:.3f}, isostatic_excess = {:.0f}; {} "
                           "relaxations",
                           j.nu_j, j.nu_unjammed, j.at_jamming.z_rattler_free, j.at_jamming.isostatic_excess,
                           j.trials);
  } catch (const Error& e) {
    j.result = std::string("jamming finder stopped: ") + e.what();
  }
  j.running = false;
  jam_.reset();
}

void SimulationThread::loop() {
  long long slice = 64, jam_slice = 64;
  double measured_sps = 0, measured_rtf = 0;
  bool dirty = true;  // something changed since the last published frame
  while (!stop_.load(std::memory_order_acquire)) {
    std::deque<Command> commands;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      commands.swap(queue_);
    }
    for (const Command& c : commands) apply(c);
    dirty = dirty || !commands.empty();
    if (mechanics_ready_.exchange(false, std::memory_order_acq_rel)) {
      collect_mechanics();
      dirty = true;
    }

    const bool run = status_.running && experiment_ && !experiment_->done();
    const bool poke_only = experiment_ && experiment_->world().poke().active() && !run && !jam_;
    if (poke_only) {
      // Held while the sweep waits: plain MD, so the packing answers the pull.
      World& w = experiment_->world();
      const auto t0 = Clock::now();
      try {
        for (long long k = 0; k < slice; ++k) w.step();
      } catch (const Error& e) {
        experiment_->set_poke({});
        fail(e.what());
      }
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      if (wall > 0) slice = std::clamp<long long>(std::llround(static_cast<double>(slice) * kSliceSeconds / wall), 1, 1'000'000);
      dirty = true;
    } else if (jam_) {
      // The finder runs on its own copy of the packing; the sweep waits for it.
      const auto t0 = Clock::now();
      advance_jamming(jam_slice);
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      if (wall > 0) jam_slice = std::clamp<long long>(std::llround(jam_slice * kSliceSeconds / wall), 1, 1'000'000);
      dirty = true;
    } else if (run) {
      World& w = experiment_->world();
      long long n = slice;
      if (status_.target_real_time_factor > 0)  // a 60th of a second of display time per slice
        n = std::min(n, std::max<long long>(1, std::llround(status_.target_real_time_factor / 60.0 / w.settings().dt)));
      const double t_sim0 = w.time();
      const auto t0 = Clock::now();
      // Each state at rest, copied for the worker while the world is still in it.
      const auto at_rest = [this](const Measurement& m, const World& world) {
        if (!status_.mechanics.on) return;
        if (!m.at_rest) {
          status_.mechanics.refused = fmt::format("the state at nu = {:.4f} did not meet the rest tolerances: not measured", m.nu);
          ++status_.mechanics.refused_serial;
          return;
        }
        request_mechanics(world, m.index, m.nu, static_cast<int>(m.direction));
      };
      try {
        experiment_->advance(n, at_rest);
        if (experiment_->holding()) status_.running = false, status_.paused_at_rigidity = true;
        if (experiment_->done()) status_.running = false;  // finished: Play says so (the GUI offers more)
      } catch (const Error& e) {
        fail(e.what());
      }
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      const double sim = w.time() - t_sim0;
      if (wall > 0) {
        slice = std::clamp<long long>(std::llround(static_cast<double>(n) * kSliceSeconds / wall), 1, 1'000'000);
        measured_sps = 0.8 * measured_sps + 0.2 * (static_cast<double>(n) / wall);
      }
      if (status_.target_real_time_factor > 0) {
        // Hold the requested pace: sleep off what this slice ran ahead, waking for commands.
        const double ahead = sim / status_.target_real_time_factor - wall;
        if (ahead > 0) {
          std::unique_lock<std::mutex> lock(mutex_);
          wake_.wait_for(lock, std::chrono::duration<double>(std::min(ahead, 0.05)),
                         [&] { return !queue_.empty() || stop_.load() || mechanics_ready_.load(); });
        }
        const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
        if (elapsed > 0) measured_rtf = 0.8 * measured_rtf + 0.2 * (sim / elapsed);
      } else if (wall > 0) {
        measured_rtf = 0.8 * measured_rtf + 0.2 * (sim / wall);
      }
      status_.steps_per_second = measured_sps;
      status_.real_time_factor = measured_rtf;
      if (w.time() >= kinetic_sample_time_) {
        status_.kinetic_history.emplace_back(w.time(), w.mean_kinetic_energy());
        if (status_.kinetic_history.size() > kHistoryCap) {  // keep every other sample
          std::size_t k = 0;
          for (std::size_t i = 0; i < status_.kinetic_history.size(); i += 2) status_.kinetic_history[k++] = status_.kinetic_history[i];
          status_.kinetic_history.resize(k);
        }
        kinetic_sample_time_ = w.time() + 10.0 * w.settings().dt;
      }
      dirty = true;
    } else {
      status_.steps_per_second = 0;
      status_.real_time_factor = 0;
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(10),
                     [&] { return !queue_.empty() || stop_.load() || mechanics_ready_.load(); });
    }
    if (dirty && wanted_.exchange(false, std::memory_order_acq_rel)) {
      publish();
      dirty = false;
    }
  }
}

}  // namespace granular
