#include "granular/jamming.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "granular/error.hpp"
#include "granular/fire.hpp"
#include "granular/nu_c.hpp"
#include "granular/observables.hpp"
#include "thread_pool.hpp"

namespace granular {

double finest_jam_tolerance(double nu) { return 8.0 * (std::nextafter(nu, 2.0) - nu); }

std::string tolerance_resolution_problem(double tolerance, double nu) {
  if (!(std::isfinite(tolerance) && std::isfinite(nu)) || tolerance >= finest_jam_tolerance(nu)) return "";
  return fmt::format("--tolerance {:.6g}: below what a double resolves at nu = {:.6g} (one step of nu there is "
                     "{:.3g}), so the bisection could never narrow the bracket to it; give at least {:.3g} (e.g. "
                     "1e-4)",
                     tolerance, nu, std::nextafter(nu, 2.0) - nu, finest_jam_tolerance(nu));
}

std::vector<std::string> JamOptions::validate() const {
  std::vector<std::string> p;
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 0.1))
    p.push_back(fmt::format("--tolerance {:.6g}: must be a packing-fraction width in (0, 0.1), the bracket the "
                            "bisection stops at (e.g. 1e-4)",
                            tolerance));
  const bool low_ok = std::isfinite(nu_low) && nu_low > 0.0 && nu_low < 1.0;
  const bool high_ok = std::isfinite(nu_high) && nu_high > 0.0 && nu_high < 1.0;
  if (tolerance > 0.0 && high_ok)
    if (std::string why = tolerance_resolution_problem(tolerance, nu_high); !why.empty()) p.push_back(why);
  const std::string window = fmt::format("--window {:.6g},{:.6g}", nu_low, nu_high);
  if (!low_ok) p.push_back(window + ": the low end must be a packing fraction in (0, 1)");
  if (!high_ok) p.push_back(window + ": the high end must be a packing fraction in (0, 1)");
  if (low_ok && high_ok && !(nu_low < nu_high))
    p.push_back(fmt::format("{}: the window is {}; give LOW,HIGH with LOW < HIGH (e.g. --window 0.78,0.90)", window,
                            nu_low == nu_high ? "empty" : "inverted"));
  if (!(std::isfinite(step) && step > 0.0 && step < 0.2))
    p.push_back(fmt::format("probe step {:.6g}: must be in (0, 0.2) (protocol.step)", step));
  if (threads < 1 || threads > 2)
    p.push_back(fmt::format("--threads {}: the finder runs 1 trial at a time, or 2 (the next one ahead); give 1 or 2",
                            threads));
  if (from_jammed && !std::isnan(start_nu))
    p.push_back(fmt::format("--from {:.6g}: a search from a jammed state starts just below it; give no start",
                            start_nu));
  if (!std::isnan(start_nu) && low_ok && high_ok && !(start_nu >= nu_low && start_nu <= nu_high))
    p.push_back(fmt::format("--from {:.6g}: must lie in the window [{:.6g}, {:.6g}]; move it or widen --window",
                            start_nu, nu_low, nu_high));
  return p;
}

bool is_jammed(const Measurement& m, bool periodic, double force_floor) {
  return rigid_backbone(m) && row_pressure(m, periodic) > force_floor;
}

JammingFinder::JammingFinder(const Settings& settings, const StabilityInfo& stability, const World& reference,
                             const JamOptions& options)
    : settings_(settings), stability_(stability), options_(options) {
  std::vector<std::string> problems = options_.validate();
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);
  // O'Hern's protocol: every trial is a minimisation, certified like a sweep's state.
  settings_.protocol.relaxation = Relaxation::Fire;
  settings_.protocol.rest = RestCriterion::Certified;
  // Every trial only minimises: FIRE with one inertia for all grains (fire.hpp).
  if (options_.uniform_inertia) {
    model_ = std::make_unique<World>(reference);
    UniformInertia minimiser = with_uniform_inertia(reference);
    reference_ = std::make_unique<World>(std::move(minimiser.world));
    stability_ = minimiser.stability;
  } else {
    reference_ = std::make_unique<World>(reference);
  }
  const State& s = reference_->state();
  free_area_ = std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
  reference_nu_ = nu_of(*reference_);
  // Trials ahead need worlds without a thread pool of their own (one core each).
  if (options_.threads > 1 && reference_->settings().threads == 1) pool_ = std::make_unique<ThreadPool>(2);
  const double start = std::isnan(options_.start_nu) ? reference_nu_ : options_.start_nu;
  if (!(start >= options_.nu_low - 1e-12 && start <= options_.nu_high + 1e-12))
    throw Error(ErrorKind::Scene, fmt::format("the packing is at nu = {:.6g}, outside the window [{:.6g}, {:.6g}]: "
                                              "widen --window or start inside it with --from NU",
                                              start, options_.nu_low, options_.nu_high));
  if (options_.from_jammed) {
    const Measurement m = measure(*reference_, settings_.box.bulk_margin, rest_tolerance(settings_.protocol));
    const bool periodic = reference_->box().periodic_y;
    if (!is_jammed(m, periodic, settings_.protocol.force_floor))
      throw Error(ErrorKind::Scene,
                  fmt::format("jamming finder: the state to decompress (nu = {:.6g}) is not jammed (P = {:.6g}, "
                              "isostatic_excess = {:.6g}): give a jammed state at rest above the jamming point",
                              reference_nu_, row_pressure(m, periodic), m.isostatic_excess));
    descend_from(std::make_unique<World>(*reference_), m, reference_nu_);
    return;
  }
  set_base(std::make_unique<World>(*reference_));
  probe_ = std::llround((start - reference_nu_) / options_.step);
  // The lowest grid point inside the window (a scan down ends there).
  low_index_ = static_cast<long long>(std::ceil((options_.nu_low - reference_nu_) / options_.step - 1e-9));
  probe_ = std::max(probe_, low_index_);
  begin_trial(std::min(grid_point(probe_), options_.nu_high));
}

JammingFinder::~JammingFinder() = default;
JammingFinder::JammingFinder(JammingFinder&&) = default;
JammingFinder& JammingFinder::operator=(JammingFinder&&) = default;

double JammingFinder::grid_point(long long k) const { return reference_nu_ + static_cast<double>(k) * options_.step; }

double JammingFinder::nu_of(const World& w) const { return free_area_ / w.box().area(); }

void compress_affinely_to(World& w, double nu, double free_area) {
  const Box& box = w.box();
  if (box.periodic_y) {
    const double scale = std::sqrt(free_area / box.area() / nu);  // isotropic: both periods
    w.scale_affine(scale, scale);
  } else {
    const double height = free_area / (box.width * nu);  // nu = A / (W H), exactly on target
    const double y_top = box.y_bottom + height + 2.0 * box.wall_radius;
    w.scale_affine(1.0, (y_top - box.y_bottom) / (box.y_top - box.y_bottom));
  }
}

void JammingFinder::set_base(std::unique_ptr<World> base) {
  base_ = std::move(base);
  ++base_generation_;
}

JammingFinder::Trial JammingFinder::start_trial(double nu) const {
  Trial t;
  t.nu = nu;
  t.base = base_generation_;
  t.world = std::make_unique<World>(*base_);
  // From rest: a jammed start state keeps FIRE's last, tiny velocities, which
  // would make a trial depend on how that state was reached.
  t.world->blend_velocities(0.0, 0.0);
  compress_affinely_to(*t.world, nu, free_area_);
  t.relaxer = std::make_unique<Relaxer>(settings_.protocol, stability_, reference_->settings());
  t.relaxer->restart(*t.world, settings_.protocol);
  return t;
}

void JammingFinder::begin_trial(double nu) {
  // Taken from the trials ahead when the search went the way they assumed.
  if (!ahead_.empty() && ahead_.front().nu == nu && ahead_.front().base == base_generation_) {
    main_ = std::move(ahead_.front());
    ahead_.erase(ahead_.begin());
    return;
  }
  for (const Trial& t : ahead_) discarded_steps_ += t.steps;
  ahead_.clear();
  main_ = start_trial(nu);
}

long long JammingFinder::run_trial(Trial& t, long long max_steps, const std::atomic<bool>* stop) const {
  const ProtocolSettings& p = settings_.protocol;
  long long i = 0;
  try {
    while (i < max_steps && !t.finished && !(stop && stop->load(std::memory_order_relaxed))) {
      ++i;
      ++t.steps;
      if (t.relaxer->step(*t.world, p, t.steps)) {
        t.finished = true;
      } else if (t.steps >= p.max_relax_steps) {
        t.finished = true;
        t.error = std::make_exception_ptr(Error(
            ErrorKind::Relaxation,
            fmt::format("jamming finder: protocol.max_relax_steps = {} reached at nu = {:.6g} without reaching "
                        "rest: {}. Raise max_relax_steps or loosen protocol.force_tolerance.",
                        p.max_relax_steps, t.nu, t.relaxer->residual(*t.world, p))));
      }
    }
  } catch (...) {  // a diverging trial: its error is raised if the search takes it
    t.finished = true;
    t.error = std::current_exception();
  }
  return i;
}

double JammingFinder::foreseen_after(double nu, std::size_t ahead) const {
  if (phase_ == Phase::Probe) {
    // Scanning up, an unjammed probe is followed by the next grid point; scanning
    // down, every probe is, to the window's low end. Both from R, whose generation
    // stays while probing.
    if (trials_.empty()) return NAN;  // the first probe decides the direction
    const long long k = probe_ + (scanning_down_ ? -1 : 1) * static_cast<long long>(ahead + 1);
    if (scanning_down_) return k < low_index_ ? NAN : grid_point(k);
    if (nu >= options_.nu_high - 1e-12) return NAN;
    return std::min(grid_point(k), options_.nu_high);
  }
  // Descending or bisecting: a jammed trial becomes the start of the next, so only
  // the unjammed branch is known ahead: the bracket [nu, nu_jammed] and its
  // midpoint, from the same state (and so on up, each assumed unjammed).
  const double mid = 0.5 * (nu + nu_jammed_);
  if (nu_jammed_ - nu <= options_.tolerance * (1.0 + 1e-9) || !(mid > nu && mid < nu_jammed_)) return NAN;
  return mid;
}

JammingFinder::Trial* JammingFinder::speculation() {
  if (!pool_ || done_) return nullptr;
  for (Trial& t : ahead_)
    if (!t.finished) return &t;
  if (ahead_.size() >= 4) return nullptr;  // each holds a world: bounded memory on large scenes
  const double next = foreseen_after(ahead_.empty() ? main_.nu : ahead_.back().nu, ahead_.size());
  if (std::isnan(next)) return nullptr;
  ahead_.push_back(start_trial(next));
  return &ahead_.back();
}

bool JammingFinder::advance(long long max_steps) {
  long long budget = max_steps;
  while (budget > 0 && !done_) {
    Trial* ahead = speculation();
    long long ran = 0;
    if (ahead) {
      // Slices short enough that a finished main trial waits little for the other.
      const long long slice = std::min<long long>(budget, 1024);
      // The trial ahead stops when the main one does: the search goes on at once.
      std::atomic<bool> main_done{false};
      pool_->run([&](int k) {
        if (k == 0) {
          ran = run_trial(main_, slice);
          main_done.store(true, std::memory_order_relaxed);
        } else {
          run_trial(*ahead, slice, &main_done);
        }
      });
    } else {
      ran = run_trial(main_, budget);
    }
    budget -= ran;
    while (main_.finished && !done_) {  // a trial taken from ahead may be finished already
      if (main_.error) std::rethrow_exception(main_.error);
      steps_ += main_.steps;
      finish_trial();
    }
  }
  return done_;
}

void JammingFinder::descend_from(std::unique_ptr<World> jammed, const Measurement& m, double nu) {
  // Bracketed from above: from here on every trial decompresses the newest jammed
  // state at rest, first by one step (Descend), then into the bracket (Bisect).
  phase_ = Phase::Descend;
  nu_jammed_ = nu;
  nu_unjammed_ = NAN;
  at_jamming_ = m;
  set_base(std::move(jammed));
  descend_or_fail(nu, m);
}

void JammingFinder::descend_or_fail(double nu, const Measurement& m) {
  const double next = nu - options_.step;
  if (next < options_.nu_low - 1e-9 * options_.step)
    throw Error(ErrorKind::Scene,
                fmt::format("jamming finder: the packing is still jammed at nu = {:.6g}, the window's low end "
                            "(P = {:.6g}, isostatic_excess = {:.6g}), so it cannot be decompressed below its jamming "
                            "point inside the window: lower --window's low end (or protocol.nu_start)",
                            nu, row_pressure(m, base_->box().periodic_y), m.isostatic_excess));
  begin_trial(next);
}

void JammingFinder::finish_trial() {
  const ProtocolSettings& p = settings_.protocol;
  Measurement m = measure(*main_.world, settings_.box.bulk_margin, rest_tolerance(p));
  m.relax_steps = main_.steps;
  const bool periodic = main_.world->box().periodic_y;
  const double pressure = row_pressure(m, periodic);
  const bool jammed = is_jammed(m, periodic, p.force_floor);
  trials_.push_back({main_.nu, jammed, main_.steps, pressure, m.z_rattler_free, m.isostatic_excess});
  const double nu = main_.nu;
  const bool at_high = nu >= options_.nu_high - 1e-12;
  const bool at_low = probe_ <= low_index_;

  if (phase_ == Phase::Probe) {
    if (trials_.size() == 1) scanning_down_ = jammed;  // the first probe decides the direction
    if (!scanning_down_) {
      // Up from an unjammed packing: the first jammed grid point ends the scan.
      if (jammed) return descend_from(std::move(main_.world), m, nu);
      if (at_high)
        throw Error(ErrorKind::Scene,
                    fmt::format("jamming finder: the packing is not jammed at nu = {:.6g}, the window's high end (no "
                                "rigid backbone holds a load), so its jamming point lies above the window: raise "
                                "--window's high end (or protocol.nu_end)",
                                nu));
      begin_trial(std::min(grid_point(++probe_), options_.nu_high));
      return;
    }
    // Down from a jammed one, through every grid point to the window's low end:
    // the lowest jammed grid point is where a scan from below stops too, even
    // where the answer changes more than once.
    if (jammed) {
      lowest_jammed_ = std::move(main_.world);
      lowest_jammed_at_ = m;
      lowest_jammed_index_ = probe_;
    }
    if (!at_low) {
      begin_trial(grid_point(--probe_));
      return;
    }
    // Jammed at the window's low end itself: descend_or_fail says so.
    const Measurement at = lowest_jammed_at_;
    return descend_from(std::move(lowest_jammed_), at, grid_point(lowest_jammed_index_));
  }

  if (jammed) {  // the newest jammed state: the next trials decompress it
    nu_jammed_ = nu;
    at_jamming_ = m;
    set_base(std::move(main_.world));
    if (phase_ == Phase::Descend) return descend_or_fail(nu, m);
  } else {
    nu_unjammed_ = nu;
    phase_ = Phase::Bisect;
  }
  const double mid = 0.5 * (nu_unjammed_ + nu_jammed_);
  // The bracket narrower than the tolerance, or as narrow as doubles go (the
  // midpoint is an end): the search ends either way, never loops on one nu.
  const bool no_room = std::isfinite(mid) && !(mid > nu_unjammed_ && mid < nu_jammed_);
  if (nu_jammed_ - nu_unjammed_ <= options_.tolerance * (1.0 + 1e-9) || no_room) {
    done_ = true;
    for (const Trial& t : ahead_) discarded_steps_ += t.steps;
    ahead_.clear();
    main_ = Trial{};
    jammed_ = model_ ? std::make_unique<World>(with_model_inertia(*base_, *model_)) : std::move(base_);
    return;
  }
  begin_trial(mid);
}

namespace {
ProtocolSettings fire_certified(ProtocolSettings p) {
  p.relaxation = Relaxation::Fire;
  p.rest = RestCriterion::Certified;
  return p;
}
}  // namespace

CompressionAboveJamming::CompressionAboveJamming(const World& jammed, double nu_j, const ProtocolSettings& protocol)
    : protocol_(fire_certified(protocol)),
      minimiser_(with_uniform_inertia(jammed)),
      relaxer_(protocol_, minimiser_.stability, minimiser_.world.settings()),
      nu_j_(nu_j) {
  const State& s = minimiser_.world.state();
  free_area_ = std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
}

long long CompressionAboveJamming::advance_to(double dnu, const std::function<void()>& poll, const std::string& who) {
  constexpr long long kSlice = 4096;
  World& w = minimiser_.world;
  const double nu = nu_j_ + dnu;
  compress_affinely_to(w, nu, free_area_);
  relaxer_.restart(w, protocol_);
  long long k = 0;
  for (;;) {
    if (k % kSlice == 0 && poll) poll();
    ++k;
    if (relaxer_.step(w, protocol_, k)) return k;
    if (k >= protocol_.max_relax_steps)
      throw Error(ErrorKind::Relaxation,
                  fmt::format("{}: protocol.max_relax_steps = {} reached at nu_J + {:.3g} = {:.6g} without reaching "
                              "rest: {}. Raise max_relax_steps or loosen protocol.force_tolerance.",
                              who, protocol_.max_relax_steps, dnu, nu, relaxer_.residual(w, protocol_)));
  }
}

}  // namespace granular
