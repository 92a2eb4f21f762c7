#include "granular/simulation_thread.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "granular/error.hpp"
#include "granular/fire.hpp"
#include "granular/nu_c.hpp"
#include "granular/relaxation.hpp"
#include "granular/rest.hpp"
#include "granular/scene_builder.hpp"
#include "granular/trajectory.hpp"

namespace granular {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSliceSeconds = 0.005;   // engine work between looks at the queue
// The steps that would have taken kSliceSeconds, had `ran` steps taken `wall`.
long long slice_for(double ran, double wall) {
  return std::clamp<long long>(std::llround(ran * kSliceSeconds / wall), 1, 1'000'000);
}
constexpr std::size_t kHistoryCap = 4000;  // kinetic-energy samples kept for the plot
// The largest packing the Mechanics measure by themselves: 2000 grains take
// 0.1-0.25 s (live_mechanics.hpp), 10^4 about 2 s; 10^5 would hold the worker
// (and a quit, which waits for it) for a minute. Beyond it: granular moduli.
constexpr int kMechanicsGrains = 20000;
// The lesson's edge of rigidity is bisected this finely in nu (start_edge).
constexpr double kEdgeTolerance = 1e-4;
constexpr double kClockWindow = 1.0;  // seconds the measured real-time factor averages over

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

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
            if (experiment_ && !experiment_->done()) {
              status_.running = true, status_.message.clear(), status_.paused_at_rigidity = false;
              clear_edge();  // the sweep's own state again, compressed on
            }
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
              hold_ = Hold::None;
              paced_ = false;
              clock_samples_.clear();  // the new world's clock starts at 0
              clear_edge();
              status_.edge = EdgeStatus{};
              status_.paused_at_rigidity = false;
              arm_lesson();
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
              // Compressing again: the lesson pauses at the onset again, in this pass.
              if (experiment_->direction() > 0) rigidity_seen_ = false;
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
              // On the world on screen; a release clears both (a hold that began on
              // the sweep's state may end over the edge of rigidity).
              if (p.poke.grain < 0) {
                experiment_->set_poke({});
                if (edge_world_) edge_world_->set_poke({});
              } else if (edge_world_) {
                edge_world_->set_poke(p.poke);
              } else {
                experiment_->set_poke(p.poke);
              }
            } catch (const Error& e) {
              fail(e.what());
            }
          },
          [&](const command::Lesson& l) {
            lesson_ = l;
            arm_lesson();
            if (hold_ == Hold::Pace && !(l.on && l.seconds_per_state > 0)) hold_until_ = Clock::now();
            if (!l.on) clear_edge();
          },
          [&](const command::CancelJamming&) {
            if (jam_) status_.jam.result = "jamming finder cancelled";
            jam_.reset();
            status_.jam.running = false;
          },
          [&](const command::SetSpeed& s) {
            status_.target_real_time_factor = s.real_time_factor;
            paced_ = false;  // the new pace from now
            clock_samples_.clear();
          },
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
  if (edge_world_) {  // the lesson's edge of rigidity on screen, at rest unless pulled
    const World& e = *edge_world_;
    if (e.poke().active() || e.steps() != edge_steps_)
      return refuse("the edge of rigidity has been pulled off rest: press Play to go on with the sweep");
    const bool have = (ms.latest && ms.latest->of.step == e.steps() && ms.latest->of.row < 0) ||
                      (ms.measuring && ms.pending.step == e.steps());
    if (!have) request_mechanics(e, -1, status_.edge.nu, 1);
    return;
  }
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
    const World& w = shown_world();
    f.snapshot = make_snapshot(w, SnapshotOptions{true, true});
    status_.done = experiment_->done();
    status_.nu = edge_world_ ? status_.edge.nu : experiment_->nu();
    status_.target_nu = experiment_->settings().protocol.step_unit == StepUnit::PackingFraction
                            ? experiment_->nu_of_grid(experiment_->protocol_state().grid_index)
                            : experiment_->nu();
    status_.mean_kinetic_energy = w.mean_kinetic_energy();
    status_.settings = experiment_->settings();
    status_.parameters = live_values(LiveContext{experiment_->settings(), experiment_->stability(), w.settings().dt});
    status_.direction = experiment_->direction();
    status_.poke = w.poke();
    status_.poke_force = w.poke_force();
    status_.phase = edge_world_                  ? "the edge of rigidity (nu_J)"
                    : edge_finder_               ? "finding the edge of rigidity"
                    : experiment_->done()        ? "done"
                    : experiment_->approaching() ? "approach to nu_start"
                                                 : label_of(experiment_->relaxer().phase());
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

void SimulationThread::arm_lesson() {
  if (!experiment_) return;
  if (!lesson_.on) return experiment_->stop_after({});
  experiment_->stop_after([this](const Measurement& m) {
    hold_ = Hold::None;
    if (!rigidity_seen_ && m.direction > 0 && m.at_rest && rigid_backbone(m)) {
      rigidity_seen_ = true;
      hold_ = Hold::Rigidity;
    } else if (lesson_.seconds_per_state > 0) {
      hold_ = Hold::Pace;
    }
    return hold_ != Hold::None;
  });
}

// The edge of rigidity: the finder descends from the sweep's first rigid state
// (it is jammed, the state one grid step below it is not) and bisects to
// kEdgeTolerance, so the class sees the packing a few contacts above isostatic
// (the teaching scene: +13 at nu_J = 0.8430, against +272 at the grid's 0.850).
void SimulationThread::start_edge() {
  status_.edge = EdgeStatus{};
  if (!lesson_.edge || experiment_->rows().empty()) return;
  const Measurement& m = experiment_->rows().back();
  const Settings& s = experiment_->settings();
  status_.edge.nu_rigid = m.nu;
  if (!is_jammed(m, s.box.boundary == Boundary::Periodic, s.protocol.force_floor)) {
    status_.edge.result = fmt::format("the backbone at nu = {:.4f} holds no load above protocol.force_floor yet: "
                                      "shown as it is",
                                      m.nu);
    return;
  }
  try {
    JamOptions o;
    o.from_jammed = true;
    o.tolerance = kEdgeTolerance;
    o.nu_low = std::min(0.5, m.nu - 0.05);
    o.nu_high = std::min(0.99, std::max(0.95, m.nu));
    o.step = s.protocol.step_unit == StepUnit::PackingFraction ? s.protocol.step : 0.01;
    o.threads = 1;  // the engine thread's: the GUI and the Mechanics have the other core
    edge_finder_ = std::make_unique<JammingFinder>(s, experiment_->stability(), experiment_->world(), o);
    status_.edge.finding = true;
  } catch (const Error& e) {
    status_.edge.result = std::string("no edge of rigidity: ") + e.what();
  }
}

void SimulationThread::advance_edge(long long steps) {
  EdgeStatus& e = status_.edge;
  try {
    const bool finished = edge_finder_->advance(steps);
    e.nu = edge_finder_->nu_jammed();
    e.nu_loose = edge_finder_->nu_unjammed();
    if (!finished) return;
    // Its clock and step count go on from the sweep's, the search's steps
    // included: the frame's step tells it from every recorded state.
    const World& j = edge_finder_->jammed_state();
    World::Counters c = j.counters();
    c.steps = experiment_->world().steps() + std::max<long long>(1, edge_finder_->steps());
    c.time = experiment_->world().time();
    edge_world_ = std::make_unique<World>(j.state(), j.box(), j.settings(), c);
    edge_steps_ = edge_world_->steps();
    e.finding = false;
    e.shown = true;
    e.nu = edge_finder_->nu_j();
    e.at = edge_finder_->at_jamming();
    e.result = fmt::format("nu_J = {:.5f}, bisected down from the sweep's first rigid state at {:.4f} (loose at "
                           "{:.5f}): Z_rf = {:.3f}, isostatic_excess = {:+.0f}",
                           e.nu, e.nu_rigid, e.nu_loose, e.at.z_rattler_free, e.at.isostatic_excess);
    // The plots' nu_J marker, as Find nu_J would set it.
    status_.jam.nu_j = e.nu;
    status_.jam.nu_unjammed = e.nu_loose;
    status_.jam.nu_jammed = e.nu;
    status_.jam.at_jamming = e.at;
    status_.jam.result = "the lesson's edge of rigidity: " + e.result;
    if (status_.mechanics.on) request_mechanics(*edge_world_, -1, e.nu, 1);
  } catch (const Error& err) {
    e = EdgeStatus{};
    e.result = std::string("no edge of rigidity: ") + err.what();
  }
  edge_finder_.reset();
}

void SimulationThread::clear_edge() {
  edge_finder_.reset();
  edge_world_.reset();
  status_.edge.finding = status_.edge.shown = false;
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

// One slice of the sweep. With a real-time factor the world's clock may run to
// pace_sim0_ + factor x (wall - pace_wall0_): a slice takes what is owed, in
// steps of the length that runs now (FIRE's own, up to dt_max_factor x time.dt;
// a step count from time.dt alone ran FIRE 3x too fast), and a slice ahead of
// the pace sleeps it off, waking for commands.
void SimulationThread::run_slice(long long& slice, double& measured_sps) {
  World& w = experiment_->world();
  const double target = status_.target_real_time_factor;
  const auto t0 = Clock::now();
  long long n = slice;
  if (target > 0) {
    if (!paced_) paced_ = true, pace_wall0_ = t0, pace_sim0_ = w.time();
    double owed = pace_sim0_ + target * seconds(t0 - pace_wall0_) - w.time();
    // A machine too busy for the pace does not sprint afterwards to catch up:
    // at most a quarter of a second's worth is owed.
    if (owed > 0.25 * target) pace_sim0_ -= owed - 0.25 * target, owed = 0.25 * target;
    if (owed <= 0) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, std::chrono::duration<double>(std::min(-owed / target, 0.02)),
                     [&] { return !queue_.empty() || stop_.load() || mechanics_ready_.load(); });
      return;
    }
    const FireRelaxation* fire = experiment_->relaxer().phase() == RelaxPhase::Fire ? experiment_->fire() : nullptr;
    const double dt = fire && fire->dt() > 0 ? fire->dt() : w.settings().dt;
    n = std::clamp<long long>(static_cast<long long>(std::ceil(owed / dt)), 1, slice);
  }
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
  const long long steps0 = w.steps();
  try {
    experiment_->advance(n, at_rest);
    if (experiment_->holding() && hold_ == Hold::Rigidity) {
      status_.running = false, status_.paused_at_rigidity = true;
      start_edge();
    } else if (experiment_->holding() && hold_ == Hold::Pace) {
      hold_until_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(lesson_.seconds_per_state));
      status_.pace_hold_left = lesson_.seconds_per_state;
    }
    if (experiment_->done()) status_.running = false;  // finished: Play says so (the GUI offers more)
  } catch (const Error& e) {
    fail(e.what());
  }
  const auto t1 = Clock::now();
  const double wall = seconds(t1 - t0);
  const long long ran = w.steps() - steps0;
  if (wall > 0 && ran > 0) {
    slice = slice_for(static_cast<double>(ran), wall);
    measured_sps = 0.8 * measured_sps + 0.2 * (static_cast<double>(ran) / wall);
  }
  status_.steps_per_second = measured_sps;
  sample_clock(t1, w.time());
  if (w.time() >= kinetic_sample_time_) {
    status_.kinetic_history.emplace_back(w.time(), w.mean_kinetic_energy());
    if (status_.kinetic_history.size() > kHistoryCap) {  // keep every other sample
      std::size_t k = 0;
      for (std::size_t i = 0; i < status_.kinetic_history.size(); i += 2) status_.kinetic_history[k++] = status_.kinetic_history[i];
      status_.kinetic_history.resize(k);
    }
    kinetic_sample_time_ = w.time() + 10.0 * w.settings().dt;
  }
}

// The measured real-time factor: the world's clock over the last kClockWindow
// seconds of running (sleeps included, holds and pauses not).
void SimulationThread::sample_clock(Clock::time_point now, double sim) {
  clock_samples_.emplace_back(now, sim);
  while (clock_samples_.size() > 2 && seconds(now - clock_samples_[1].first) >= kClockWindow) clock_samples_.pop_front();
  const double span = seconds(now - clock_samples_.front().first);
  if (span >= 0.1) status_.real_time_factor = (sim - clock_samples_.front().second) / span;
}

void SimulationThread::loop() {
  long long slice = 64, jam_slice = 64;
  double measured_sps = 0;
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
    if (experiment_ && !experiment_->holding()) hold_ = Hold::None;

    const bool run = status_.running && experiment_ && !experiment_->done();
    const bool poke_only = experiment_ && shown_world().poke().active() && !run && !jam_;
    const bool pace_hold = run && hold_ == Hold::Pace;
    if (!run || pace_hold) paced_ = false, clock_samples_.clear();  // the pace restarts where running resumes
    if (!pace_hold) status_.pace_hold_left = 0;
    if (status_.pulling != poke_only) status_.pulling = poke_only, dirty = true;
    if (poke_only) {
      // Held while the sweep waits: plain MD, so the packing answers the pull
      // (and the status says so, steps per second included).
      World& w = shown_world();
      const auto t0 = Clock::now();
      const long long steps0 = w.steps();
      try {
        for (long long k = 0; k < slice; ++k) w.step();
      } catch (const Error& e) {
        experiment_->set_poke({});
        if (edge_world_) edge_world_->set_poke({});
        fail(e.what());
      }
      const auto t1 = Clock::now();
      const double wall = seconds(t1 - t0);
      if (wall > 0) {
        slice = slice_for(static_cast<double>(slice), wall);
        measured_sps = 0.8 * measured_sps + 0.2 * (static_cast<double>(w.steps() - steps0) / wall);
      }
      status_.steps_per_second = measured_sps;
      sample_clock(t1, w.time());
      dirty = true;
    } else if (jam_) {
      // The finder runs on its own copy of the packing; the sweep waits for it.
      const auto t0 = Clock::now();
      advance_jamming(jam_slice);
      const double wall = seconds(Clock::now() - t0);
      if (wall > 0) jam_slice = slice_for(static_cast<double>(jam_slice), wall);
      dirty = true;
    } else if (edge_finder_) {
      const auto t0 = Clock::now();
      advance_edge(edge_slice_);
      const double wall = seconds(Clock::now() - t0);
      if (wall > 0) edge_slice_ = slice_for(static_cast<double>(edge_slice_), wall);
      dirty = true;
    } else if (pace_hold) {
      // The lesson holds the state just recorded on screen, counting down; the
      // next advance moves on from it.
      const double left = seconds(hold_until_ - Clock::now());
      status_.steps_per_second = 0, status_.real_time_factor = 0;  // nothing runs meanwhile
      if (left <= 0) {
        hold_ = Hold::None;
      } else {
        if (std::abs(left - status_.pace_hold_left) > 0.1) status_.pace_hold_left = left, dirty = true;
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait_for(lock, std::chrono::duration<double>(std::min(left, 0.02)),
                       [&] { return !queue_.empty() || stop_.load() || mechanics_ready_.load(); });
      }
    } else if (run) {
      run_slice(slice, measured_sps);
      dirty = true;
    } else {
      status_.steps_per_second = 0;
      status_.real_time_factor = 0;
      measured_sps = 0;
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
