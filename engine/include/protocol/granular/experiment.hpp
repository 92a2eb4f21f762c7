// The seed's experiment (docs/physics.md, The protocol): relax to the kinetic-energy
// threshold, measure, compress, repeat until nu_end.
//
// Design note. The nu grid is met exactly, with no fmod tolerance (the seed's
// "Approximating zero" appendix): the k-th measurement is taken with the walls at
// H = A_free / (W nu_k), nu_k = nu_start + k step, computed from k (no running
// sum). The approach from the placement packing to nu_start uses the same grid
// with k < 0, records nothing, and is affine and unrelaxed: one grid step per
// slowest collision time (see relaxed()). With step_unit = displacement every relaxed state
// is recorded instead. The experiment advances in slices of at most max_steps so
// that a command line, a GUI thread or a test can drive it and stop anywhere.
// How each state is brought to rest, and when it counts as rest, is the Relaxer's
// (relaxation.hpp): by default the seed's dashpot dynamics, then FIRE until the
// rest certificate (rest.hpp) holds. A state that cannot reach rest within
// protocol.max_relax_steps is not recorded: advance() throws Error(Relaxation)
// naming nu and the residual.
//   One inertia (ExperimentOptions::uniform_inertia). A sweep relaxed by FIRE
// alone (protocol.relaxation = "fire") only minimises E_p at each state: its
// masses are FIRE's metric, not dynamics anyone watches. An ensemble member runs
// such a sweep with every free grain at the mean free mass and the step scaled to
// keep dt / t_col of the smallest pair (with_uniform_inertia, fire.hpp), as the
// jamming finder's trials do: FIRE's step is then no longer set by the lightest
// pair while its slowest modes move the heaviest. The states are minima of the
// same packing, certified the same way; the command line's and the GUI's sweeps
// keep the scene's masses (the dashpot route needs them, and the GUI shows the
// motion).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "granular/observables.hpp"
#include "granular/relaxation.hpp"
#include "granular/scene_builder.hpp"
#include "granular/settings.hpp"
#include "granular/world.hpp"

namespace granular {

// Where the protocol is, exactly enough to resume (checkpoint).
struct ProtocolState {
  long long grid_index = 0;        // k of the target the walls are at now
  long long relax_steps = 0;       // steps since the last compression
  long long rows_recorded = 0;
  bool done = false;
  long long direction = 1;         // +1: compressing towards nu_end; -1: decompressing towards nu_start
  bool holding = false;            // stopped at a recorded state (stop_after); compresses on next
  Relaxer::Progress relaxer;       // inside the running relaxation
};

struct ExperimentOptions {
  // FIRE with one inertia for all grains (above); only with protocol.relaxation =
  // "fire" (the constructor throws Error(Scene) otherwise).
  bool uniform_inertia = false;
};

class Experiment {
 public:
  explicit Experiment(const Settings& settings, const ExperimentOptions& options = {});  // throws Error
  // Resume: the world's state and counters and the protocol state (with the
  // relaxation's progress) as saved.
  Experiment(const Settings& settings, State state, Box box, const World::Counters& counters,
             const ProtocolState& protocol, std::vector<Measurement> rows);

  // Called at each recorded relaxed state, with the world still in it (before the
  // compression that follows): what a picture of that state is drawn from.
  using RelaxedObserver = std::function<void(const Measurement&, const World&)>;

  // Advances by at most max_steps MD steps; returns the rows recorded meanwhile.
  // Throws Error(Divergence) or Error(Relaxation).
  std::vector<Measurement> advance(long long max_steps, const RelaxedObserver& observer = {});
  bool done() const { return protocol_.done; }

  // nu the walls are at now (box packing) and the target of the running relaxation.
  double nu() const;
  double nu_of_grid(long long k) const;
  const World& world() const { return *world_; }
  World& world() { return *world_; }
  const Settings& settings() const { return settings_; }
  const StabilityInfo& stability() const { return stability_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  const std::vector<Measurement>& rows() const { return rows_; }
  ProtocolState protocol_state() const;
  long long min_relax_steps() const { return relaxer_->min_steps(); }
  const Relaxer& relaxer() const { return *relaxer_; }
  // FIRE's state when protocol.relaxation uses it (else null).
  const FireRelaxation* fire() const { return relaxer_->fire(); }
  // True while the walls approach nu_start (unrecorded, unrelaxed).
  bool approaching() const;

  // A live parameter (live_parameters.hpp) by its scene key, from the next step on.
  // The settings are copied, changed and validated as a scene file is; only a
  // valid copy replaces them and reaches the world. A change of the law or the
  // step pins time.dt to the running step first (it would otherwise be re-derived
  // from gamma_n), so settings() always says what runs. Throws Error(Scene).
  void set_parameter(std::string_view key, double value);

  // Unjamming: from here on the sweep runs the other way (decompressing, always
  // affine, towards protocol.nu_start; or compressing again, towards nu_end),
  // recording each state at rest on the same grid with Measurement::direction. A
  // finished sweep continues. Throws Error(Scene) when there is nowhere to go.
  void reverse();
  int direction() const { return static_cast<int>(protocol_.direction); }
  // Continue the sweep up to nu_end (validated as protocol.nu_end is); a finished
  // sweep resumes compressing.
  void extend(double nu_end);
  // Stop advancing right after recording a state `when` accepts, the world still
  // in that state, until the next advance() (which compresses on): the GUI's
  // lesson stops where the backbone first turns rigid. Empty: never.
  void stop_after(std::function<bool(const Measurement&)> when) { stop_after_ = std::move(when); }
  bool holding() const { return protocol_.holding; }

  // The poke spring (World::set_poke); clearing it starts the relaxation afresh,
  // since the packing it leaves is not the one being relaxed.
  void set_poke(const Poke& p);

 private:
  void init_limits();
  void on_relaxed(std::vector<Measurement>& out, const RelaxedObserver& observer);
  void compress();
  void compress_to_height(double packing_height);
  bool at_end() const;

  Settings settings_;
  StabilityInfo stability_;
  std::vector<std::string> warnings_;
  std::unique_ptr<World> world_;
  ProtocolState protocol_;
  std::vector<Measurement> rows_;
  std::unique_ptr<Relaxer> relaxer_;
  std::function<bool(const Measurement&)> stop_after_;
  double free_area_ = 0.0;
};

}  // namespace granular
