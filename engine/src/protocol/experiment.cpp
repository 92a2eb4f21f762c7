#include "granular/experiment.hpp"

#include <fmt/format.h>

#include <cmath>

#include "granular/error.hpp"
#include "granular/fire.hpp"
#include "granular/live_parameters.hpp"

namespace granular {

Experiment::Experiment(const Settings& settings, const ExperimentOptions& options) : settings_(settings) {
  if (options.uniform_inertia && settings_.protocol.relaxation != Relaxation::Fire)
    throw Error(ErrorKind::Scene, "one inertia for all grains is for sweeps relaxed by FIRE alone: with "
                                  "protocol.relaxation = \"dashpot\" or \"dashpot-fire\" the masses are the dynamics'");
  InitialScene scene = build_scene(settings_);
  stability_ = scene.stability;
  warnings_ = std::move(scene.warnings);
  world_ = std::make_unique<World>(std::move(scene.state), scene.box, scene.world);
  if (options.uniform_inertia) {
    UniformInertia u = with_uniform_inertia(*world_);
    world_ = std::make_unique<World>(std::move(u.world));
    stability_ = u.stability;
  }
  init_limits();
  // The placement is at rest but off the grid: start with the walls at the first
  // grid point above it (k < 0 is the unrecorded approach to nu_start).
  if (settings_.protocol.step_unit == StepUnit::PackingFraction) {
    const ProtocolSettings& p = settings_.protocol;
    const double x = (nu() - p.nu_start) / p.step;
    double k = std::floor(x);
    // A configuration denser than nu_start that sits on a grid point (a dump at
    // nu_end, say) starts on it, not one step above.
    if (k >= 0.0 && std::abs(x - std::round(x)) < 1e-6) k = std::round(x) - 1.0;
    protocol_.grid_index = static_cast<long long>(k);
    // A starting configuration denser than nu_start: the sweep can only begin
    // above it, and past nu_end there is nothing to record.
    if (k >= 0.0) {
      const double first = nu_of_grid(protocol_.grid_index + 1);
      if (first > p.nu_end + 1e-6 * p.step)
        throw Error(ErrorKind::Scene,
                    fmt::format("the starting configuration is at nu = {:.6g}, so the first state on the grid would be "
                                "nu = {:.6g}, above protocol.nu_end = {:.6g}: nothing to sweep. Raise protocol.nu_end "
                                "to at least {:.6g}, or start from a looser configuration",
                                nu(), first, p.nu_end, first));
      warnings_.push_back(fmt::format(
          "the starting configuration is at nu = {:.6g}, denser than protocol.nu_start = {:.6g}: the sweep begins at "
          "nu = {:.6g}, the first grid point at or above it, and nothing below is recorded",
          nu(), p.nu_start, first));
    }
    compress();
  } else {
    protocol_.grid_index = -1;
    relaxer_->restart(*world_, settings_.protocol);
  }
}

Experiment::Experiment(const Settings& settings, State state, Box box, const World::Counters& counters,
                       const ProtocolState& protocol, std::vector<Measurement> rows)
    : settings_(settings), protocol_(protocol), rows_(std::move(rows)) {
  InitialScene scene = build_scene(settings_);  // validation and dt, as in the original run
  stability_ = scene.stability;
  warnings_ = std::move(scene.warnings);
  world_ = std::make_unique<World>(std::move(state), box, scene.world, counters);
  init_limits();
  relaxer_->restore(protocol_.relaxer);
}

void Experiment::init_limits() {
  const State& s = world_->state();
  free_area_ = std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
  relaxer_ = std::make_unique<Relaxer>(settings_.protocol, stability_, world_->settings());
  if (!relaxer_->warning().empty()) warnings_.push_back(relaxer_->warning());
  const long long min_steps = relaxer_->min_steps();
  if (settings_.protocol.max_relax_steps < min_steps) {
    throw Error(ErrorKind::Scene,
                fmt::format("protocol.max_relax_steps = {} can never relax: a state is not called relaxed before "
                            "the slowest contact's collision time, {} steps here; use max_relax_steps >= {}.",
                            settings_.protocol.max_relax_steps, min_steps, 100 * min_steps));
  }
}

double Experiment::nu() const { return free_area_ / world_->box().area(); }

double Experiment::nu_of_grid(long long k) const {
  return settings_.protocol.nu_start + static_cast<double>(k) * settings_.protocol.step;
}

bool Experiment::approaching() const {
  return settings_.protocol.step_unit == StepUnit::PackingFraction && protocol_.grid_index < 0;
}

ProtocolState Experiment::protocol_state() const {
  ProtocolState p = protocol_;
  p.relaxer = relaxer_->progress();
  return p;
}

void Experiment::set_parameter(std::string_view key, double value) {
  const LiveParameter* p = find_live_parameter(key);
  if (!p) {
    std::vector<std::string_view> known;
    for (const LiveParameter& q : live_parameters()) known.push_back(q.key);
    throw Error(ErrorKind::Scene, fmt::format("'{}' is not a live parameter; the live ones are {} (others need a new "
                                              "scene: Apply and reset)",
                                              key, fmt::join(known, ", ")));
  }
  Settings next = settings_;
  if (p->world && next.time.dt == 0.0) next.time.dt = world_->settings().dt;
  p->set(next, value);
  const std::vector<std::string> problems = validate_running(next, stability_, key);
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);
  settings_ = next;
  if (p->world) {
    world_->set_law(ContactLaw{next.contact.k_n, next.contact.gamma_n, next.contact.non_attractive});
    world_->set_dt(next.time.dt);
  }
}

std::vector<Measurement> Experiment::advance(long long max_steps, const RelaxedObserver& observer) {
  std::vector<Measurement> out;
  const ProtocolSettings& p = settings_.protocol;
  if (protocol_.holding) {  // stopped at a recorded state (stop_after): move on from it now
    protocol_.holding = false;
    if (at_end()) protocol_.done = true;
    else compress();
  }
  for (long long i = 0; i < max_steps && !protocol_.done && !protocol_.holding; ++i) {
    ++protocol_.relax_steps;
    if (approaching()) {
      // The approach to nu_start (k < 0) is not measured: a continuous affine
      // compression at one grid step per slowest collision time, with the
      // dashpots on. Waiting for a dilute gas to relax through rare collisions
      // took over 90% of a sweep; the first state at nu_start is relaxed like
      // every measured one. While no two grains touch (the placement leaves them
      // apart) there is nothing to wait for, moving or not: the next grid step
      // follows at once, so a large scene reaches its first contacts in a few
      // steps instead of minutes.
      world_->step();
      const bool touching = world_->ledger().potential > 0.0;
      if (protocol_.relax_steps >= relaxer_->min_steps() || !touching) on_relaxed(out, observer);
      continue;
    }
    if (relaxer_->step(*world_, p, protocol_.relax_steps)) {
      on_relaxed(out, observer);
    } else if (protocol_.relax_steps >= p.max_relax_steps) {
      if (p.rest == RestCriterion::Kinetic)
        throw Error(ErrorKind::Relaxation,
                    fmt::format("protocol.max_relax_steps = {} reached at nu = {:.6g} without relaxing: the mean "
                                "kinetic energy per grain is {:.3g}, above protocol.relaxation_threshold = {:.3g}. "
                                "Raise max_relax_steps or the threshold, or use contact.gamma_n > 0.",
                                p.max_relax_steps, nu(), world_->mean_kinetic_energy(), p.relaxation_threshold));
      throw Error(ErrorKind::Relaxation,
                  fmt::format("protocol.max_relax_steps = {} reached at nu = {:.6g} without reaching rest: {}. The "
                              "state is not recorded. Raise max_relax_steps, loosen protocol.force_tolerance, or "
                              "relax with protocol.relaxation = \"fire\" or \"dashpot-fire\".",
                              p.max_relax_steps, nu(), relaxer_->residual(*world_, p)));
    }
  }
  return out;
}

void Experiment::on_relaxed(std::vector<Measurement>& out, const RelaxedObserver& observer) {
  const ProtocolSettings& p = settings_.protocol;
  const bool on_grid = p.step_unit == StepUnit::PackingFraction;
  const bool record = on_grid ? protocol_.grid_index >= 0 : nu() >= p.nu_start - 1e-12;
  if (record) {
    Measurement m = measure(*world_, settings_.box.bulk_margin,
                            rest_tolerance(p));
    m.index = protocol_.rows_recorded++;
    m.grid_index = on_grid ? protocol_.grid_index : -1;
    m.relax_steps = protocol_.relax_steps;
    m.direction = protocol_.direction;
    rows_.push_back(m);
    out.push_back(m);
    if (observer) observer(m, *world_);
    if (stop_after_ && stop_after_(m)) {
      protocol_.holding = true;
      return;
    }
  }
  if (at_end()) {
    protocol_.done = true;
    return;
  }
  compress();
}

bool Experiment::at_end() const {
  const ProtocolSettings& p = settings_.protocol;
  const bool on_grid = p.step_unit == StepUnit::PackingFraction;
  // On the grid the last state is the last grid point at or below nu_end (and the
  // first at or above nu_start going down), never one past it: nu_end = 0.896 with
  // step 0.01 ends at 0.89. The 1e-6 step of slack absorbs the rounding of
  // nu_start + k step (0.75 + 15 * 0.01 = 0.9000000000000001 is 0.90).
  const double slack = 1e-6 * p.step;
  if (protocol_.direction < 0)
    return on_grid ? nu_of_grid(protocol_.grid_index - 1) < p.nu_start - slack : nu() <= p.nu_start;
  return on_grid ? nu_of_grid(protocol_.grid_index + 1) > p.nu_end + slack : nu() >= p.nu_end;
}

void Experiment::reverse() {
  if (approaching())
    throw Error(ErrorKind::Scene, "the sweep has not reached protocol.nu_start yet: there is nothing to decompress");
  protocol_.direction = -protocol_.direction;
  if (at_end()) {
    protocol_.direction = -protocol_.direction;
    throw Error(ErrorKind::Scene, protocol_.direction > 0
                                      ? "the packing is at protocol.nu_start already: it cannot be decompressed below "
                                        "where the sweep began (lower protocol.nu_start in a new scene)"
                                      : "the packing is at protocol.nu_end already: raise protocol.nu_end (Extend) to "
                                        "compress further");
  }
  protocol_.done = false;
  compress();
}

void Experiment::extend(double nu_end) {
  Settings next = settings_;
  next.protocol.nu_end = nu_end;
  const std::vector<std::string> problems = validate_running(next, stability_);
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);
  settings_ = next;
  if (protocol_.done && protocol_.direction > 0 && !at_end()) {
    protocol_.done = false;
    compress();
  }
}

void Experiment::set_poke(const Poke& p) {
  const bool was = world_->poke().active();
  world_->set_poke(p);
  protocol_.relax_steps = 0;  // a held grain is no relaxation failing
  if (was && !world_->poke().active()) relaxer_->restart(*world_, settings_.protocol);
}

void Experiment::compress() {
  const ProtocolSettings& p = settings_.protocol;
  const Box& box = world_->box();
  protocol_.relax_steps = 0;
  if (p.step_unit == StepUnit::PackingFraction) {
    protocol_.grid_index += protocol_.direction;
    const double nu_k = nu_of_grid(protocol_.grid_index);
    if (box.periodic_y) {
      const double s = std::sqrt(nu() / nu_k);  // isotropic: both periods shrink (or grow) by s
      world_->scale_affine(s, s);
    } else {
      compress_to_height(free_area_ / (box.width * nu_k));
    }
  } else {
    const double h = box.packing_height() - static_cast<double>(protocol_.direction) * p.step;
    if (h <= 2.0 * world_->state().radius.head(world_->state().n_free).maxCoeff()) {
      protocol_.done = true;  // the walls cannot come closer than a grain
      return;
    }
    compress_to_height(h);
  }
  relaxer_->restart(*world_, p);  // a new relaxation after each move
}

void Experiment::compress_to_height(double packing_height) {
  const Box& box = world_->box();
  const double y_top = box.y_bottom + packing_height + 2.0 * box.wall_radius;
  // The approach to nu_start (k < 0) is always affine: it is not measured, and
  // moving every grain with the wall reaches nu_start without shocks, so the
  // dilute gas need not be relaxed by rare collisions after each wall jump.
  const bool approach = settings_.protocol.step_unit == StepUnit::PackingFraction && protocol_.grid_index <= 0;
  // Decompression is affine too: a wall that jumps away leaves the packing behind.
  if (settings_.protocol.mode == CompressionMode::Affine || approach || protocol_.direction < 0)
    world_->scale_affine(1.0, (y_top - box.y_bottom) / (box.y_top - box.y_bottom));
  else
    world_->move_top_wall(y_top);
}

}  // namespace granular
