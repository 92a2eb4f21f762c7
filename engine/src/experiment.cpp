#include "granular/experiment.hpp"

#include <cmath>
#include <cstdio>

#include "granular/error.hpp"

namespace granular {

Experiment::Experiment(const Settings& settings) : settings_(settings) {
  InitialScene scene = build_scene(settings_);
  stability_ = scene.stability;
  warnings_ = std::move(scene.warnings);
  world_ = std::make_unique<World>(std::move(scene.state), scene.box, scene.world);
  init_limits();
  // The placement is at rest but off the grid: start with the walls at the first
  // grid point above it (k < 0 is the unrecorded approach to nu_start).
  if (settings_.protocol.step_unit == StepUnit::PackingFraction) {
    const double k = std::floor((nu() - settings_.protocol.nu_start) / settings_.protocol.step);
    protocol_.grid_index = static_cast<long long>(k);
    compress();
  } else {
    protocol_.grid_index = -1;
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
}

void Experiment::init_limits() {
  const State& s = world_->state();
  free_area_ = std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
  // Do not call a state relaxed before the slowest contact could act: a wall jump
  // leaves velocities at 0 for a moment, with the overlap not yet felt.
  min_relax_steps_ = std::max<long long>(1, std::llround(std::ceil(stability_.t_col_heaviest / world_->settings().dt)));
  if (settings_.protocol.max_relax_steps < min_relax_steps_) {
    char msg[384];
    std::snprintf(msg, sizeof msg,
                  "protocol.max_relax_steps = %lld can never relax: a state is not called relaxed before "
                  "the slowest contact's collision time, %lld steps here; use max_relax_steps >= %lld.",
                  settings_.protocol.max_relax_steps, min_relax_steps_, 100 * min_relax_steps_);
    throw Error(ErrorKind::Scene, msg);
  }
  if (settings_.protocol.relaxation == Relaxation::Fire) {
    const double dt = world_->settings().dt;
    fire_ = std::make_unique<FireRelaxation>(settings_.protocol.fire, dt);
    // FIRE runs on the springs alone (fire.hpp), so its step is bounded by the
    // scene's stability bound at gamma_n = 0 (scene_builder.hpp).
    const double bound = stability_bound(world_->settings().law.k_n, 0.0, stability_.m_ij_min);
    if (!(fire_->dt_max() < bound)) {
      char msg[512];
      std::snprintf(msg, sizeof msg,
                    "protocol.fire.dt_max_factor = %.6g: FIRE's largest step, %.6g x dt = %.6g, must stay below "
                    "the stability bound without the dashpot, %.6g, of the smallest pair (use dt_max_factor below "
                    "%.6g, or a smaller time.dt / time.dt_fraction)",
                    settings_.protocol.fire.dt_max_factor, settings_.protocol.fire.dt_max_factor, fire_->dt_max(),
                    bound, bound / dt);
      throw Error(ErrorKind::Scene, msg);
    }
    // After a live change of dt (GUI) dt_max_factor dt may reach the bound: cap it.
    fire_dt_cap_ = 0.999 * bound;
  }
}

double Experiment::nu() const { return free_area_ / world_->box().area(); }

double Experiment::nu_of_grid(long long k) const {
  return settings_.protocol.nu_start + static_cast<double>(k) * settings_.protocol.step;
}

bool Experiment::relaxed() const {
  if (protocol_.relax_steps < min_relax_steps_) return false;
  // The approach to nu_start (k < 0) is not measured: it is a continuous affine
  // compression at one grid step per slowest collision time. Waiting for a dilute
  // gas to relax through rare collisions took over 90% of a sweep; the first state
  // at nu_start is relaxed to the threshold like every measured one.
  if (settings_.protocol.step_unit == StepUnit::PackingFraction && protocol_.grid_index < 0) return true;
  if (!(world_->mean_kinetic_energy() <= settings_.protocol.relaxation_threshold)) return false;
  // FIRE: its reset zeroes every velocity, so after one the state is not called
  // relaxed before the slowest contact could act again, as after a wall jump (fire.hpp).
  if (fire_active())
    return fire_->time_since_reset() >= stability_.t_col_heaviest && fire_->forces_balanced(*world_);
  return true;
}

bool Experiment::fire_active() const {
  // Never on the approach to nu_start (k < 0): it is not relaxed, only compressed.
  return fire_ && (settings_.protocol.step_unit != StepUnit::PackingFraction || protocol_.grid_index >= 0);
}

std::vector<Measurement> Experiment::advance(long long max_steps, const RelaxedObserver& observer) {
  std::vector<Measurement> out;
  for (long long i = 0; i < max_steps && !protocol_.done; ++i) {
    const bool fire = fire_active();
    if (fire) {
      fire_->step(*world_);  // FIRE's dt, the dashpot suspended
    } else {
      world_->set_dashpot_suspended(false);
      world_->step();
    }
    ++protocol_.relax_steps;
    if (relaxed()) {
      on_relaxed(out, observer);
    } else if (protocol_.relax_steps >= settings_.protocol.max_relax_steps) {
      char msg[512];
      std::snprintf(msg, sizeof msg,
                    "protocol.max_relax_steps = %lld reached at nu = %.6g without relaxing: the mean "
                    "kinetic energy per grain is %.3g, above protocol.relaxation_threshold = %.3g. "
                    "Raise max_relax_steps or the threshold, or use contact.gamma_n > 0.",
                    settings_.protocol.max_relax_steps, nu(), world_->mean_kinetic_energy(),
                    settings_.protocol.relaxation_threshold);
      throw Error(ErrorKind::Relaxation, msg);
    } else if (fire) {
      fire_->update(*world_);  // Bitzek's F1 - F4 after the convergence check
    }
  }
  return out;
}

void Experiment::on_relaxed(std::vector<Measurement>& out, const RelaxedObserver& observer) {
  const ProtocolSettings& p = settings_.protocol;
  const bool on_grid = p.step_unit == StepUnit::PackingFraction;
  const bool record = on_grid ? protocol_.grid_index >= 0 : nu() >= p.nu_start - 1e-12;
  if (record) {
    Measurement m = measure(*world_, settings_.box.bulk_margin);
    m.index = protocol_.rows_recorded++;
    m.grid_index = on_grid ? protocol_.grid_index : -1;
    m.relax_steps = protocol_.relax_steps;
    rows_.push_back(m);
    out.push_back(m);
    if (observer) observer(m, *world_);
  }
  const bool at_end = on_grid ? nu_of_grid(protocol_.grid_index) >= p.nu_end - 0.5 * p.step
                              : nu() >= p.nu_end;
  if (at_end) {
    protocol_.done = true;
    return;
  }
  compress();
}

void Experiment::compress() {
  const ProtocolSettings& p = settings_.protocol;
  const Box& box = world_->box();
  protocol_.relax_steps = 0;
  if (fire_) fire_->restart(world_->settings().dt, fire_dt_cap_);  // a new minimisation after each move
  if (p.step_unit == StepUnit::PackingFraction) {
    ++protocol_.grid_index;
    const double nu_k = nu_of_grid(protocol_.grid_index);
    if (box.periodic_y) {
      const double s = std::sqrt(nu() / nu_k);  // isotropic: both periods shrink by s
      world_->scale_affine(s, s);
    } else {
      compress_to_height(free_area_ / (box.width * nu_k));
    }
  } else {
    const double h = box.packing_height() - p.step;
    if (h <= 2.0 * world_->state().radius.head(world_->state().n_free).maxCoeff()) {
      protocol_.done = true;  // the walls cannot come closer than a grain
      return;
    }
    compress_to_height(h);
  }
}

void Experiment::compress_to_height(double packing_height) {
  const Box& box = world_->box();
  const double y_top = box.y_bottom + packing_height + 2.0 * box.wall_radius;
  // The approach to nu_start (k < 0) is always affine: it is not measured, and
  // moving every grain with the wall reaches nu_start without shocks, so the
  // dilute gas need not be relaxed by rare collisions after each wall jump.
  const bool approach = settings_.protocol.step_unit == StepUnit::PackingFraction && protocol_.grid_index <= 0;
  if (settings_.protocol.mode == CompressionMode::Affine || approach)
    world_->scale_affine(1.0, (y_top - box.y_bottom) / (box.y_top - box.y_bottom));
  else
    world_->move_top_wall(y_top);
}

}  // namespace granular
