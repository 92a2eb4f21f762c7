// The world: state, box, neighbour list and the time step that advances them.
//
// step() is one velocity-Verlet step (docs/physics.md, Time stepping) and reads as the physics it
// runs, each phase timed into profile():
//   integrate (first half: kick to t + dt/2, drift to t + dt)
//   neighbours (rebuild the Verlet list when a grain moved skin/2)
//   forces     (contact law at t + dt, dashpot on the chosen velocity)
//   integrate  (second half: kick to t + dt; corrector pass if asked for)
//   onsets     (contacts that began or ended within the step, with
//               contact_onset = Crossing: timed with the forces)
//   walls      (wall load; containment check)
//   observables (kinetic energy, energy ledger, divergence guard)
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "granular/contact.hpp"
#include "granular/contact_law.hpp"
#include "granular/state.hpp"
#include "granular/step_scheme.hpp"

namespace granular {

// The step's machinery is private to the core (beside its sources): a program
// sees the World, never its neighbour list, force kernels or thread pool.
class NeighbourList;       // neighbour_list.hpp
class ForceKernelChoice;   // force_kernel_choice.hpp
struct ForceTotals;        // forces.hpp

// The load the grains put on the wall rows (walls.hpp measures it).
struct WallLoad {
  double top = 0.0;     // force the grains exert on the top wall, +y pushes it up
  double bottom = 0.0;  // force on the bottom wall, +: pushed down
  double top_x = 0.0;   // force the grains exert on the top wall along +x
};

struct StepProfile {  // seconds spent per phase, summed over `steps`
  double integrate = 0, neighbours = 0, forces = 0, walls = 0, observables = 0;
  long long steps = 0;
  // Rebuilds of the neighbour list within those steps (not the ones after a wall
  // or box move): neighbours / neighbour_builds is what one rebuild costs.
  long long neighbour_builds = 0;
  double total() const { return integrate + neighbours + forces + walls + observables; }
};

// Work done on the grains, energy dissipated, and what is left (docs/physics.md,
// Measured). The residual is the integrator's energy error.
struct EnergyLedger {
  double initial = 0.0;        // E_k + E_p when the run started
  double external_work = 0.0;  // done on the grains by wall or box moves
  double dissipated = 0.0;     // by the dashpots (trapezoidal in time)
  double kinetic = 0.0, potential = 0.0;  // now
  double total() const { return kinetic + potential; }
  double residual() const { return total() - (initial + external_work - dissipated); }
};

// A spring from one grain to a point the user drags (the GUI's "poke a grain"):
// F = k (X - x_i), minimum image, its magnitude bounded by max_force (past a
// stretch of max_force / k the force stays max_force along X - x_i, so a fast or
// long drag pulls no harder than a short one). Its energy, the integral of that
// force (1/2 k d^2, then linear in d), counts as potential energy, so setting,
// moving or clearing it is work done on the grains, booked in the ledger as
// external work; while it holds, the ledger residual stays the integrator's error.
struct Poke {
  int grain = -1;  // < 0: none
  double x = 0.0, y = 0.0;
  double stiffness = 0.0;
  double max_force = std::numeric_limits<double>::infinity();
  bool active() const { return grain >= 0 && stiffness > 0.0; }
};

struct WorldSettings {
  ContactLaw law;
  double dt = 0.02;
  DampingVelocity damping = DampingVelocity::HalfStep;
  ContactOnset contact_onset = ContactOnset::Step;  // step_scheme.hpp
  double skin = 0.3;           // Verlet-list skin, in x0
  bool ledger = true;          // energy sums in the force kernel (a few flops a contact)
  int containment_interval = 32;  // steps between wall-containment checks
  // Threads of the step. With 1 the sums run in list order; with T > 1 the force
  // pass (from kParallelPairs listed pairs) has each thread sum its share of grains
  // into its own buffer, the buffers added in thread order, and the rest of the
  // step (from kParallelGrains free grains) splits into T ranges of grains:
  // deterministic for a given T, equal to 1 thread to round-off.
  int threads = 1;
};

class World {
 public:
  World(State s, Box box, WorldSettings settings);

  // Counters of a world as a checkpoint saves them.
  struct Counters {
    double time = 0.0;
    long long steps = 0;
    EnergyLedger ledger;
    double last_dissipation = 0.0;
  };
  // Resume exactly: keeps the forces in `s` (they were computed with the velocity
  // the damping scheme chose, which a fresh force pass could not repeat) and the
  // counters, so the next step is bit for bit the one an uninterrupted run takes.
  World(State s, Box box, WorldSettings settings, const Counters& restore);

  // One step; throws Error(Divergence) naming the step, the grain and a fix.
  void step();
  // One step of length dt instead of settings().dt, which stays as it is: for a
  // relaxation that chooses its own step (FIRE, fire.hpp). step() is step(settings().dt).
  void step(double dt);

  // A velocity move that is not the equations of motion (FIRE's mixing and reset,
  // fire.hpp): v <- a v + b F / m for every free grain, F the force now. The kinetic
  // energy it removes is booked as dissipated, so that the ledger residual stays
  // the integrator's error.
  void blend_velocities(double a, double b);

  // While on, the force law has gamma_n = 0 (the spring alone): a minimiser that
  // brings its own dissipation relaxes the springs' energy landscape. settings() is
  // unchanged, and so are wall moves (they refresh the forces with the dashpot).
  void set_dashpot_suspended(bool on) { dashpot_suspended_ = on; }
  bool dashpot_suspended() const { return dashpot_suspended_; }

  // Sets, moves or clears (grain < 0) the poke spring; throws Error(Scene) for a
  // grain that is not free, a stiffness that is not finite and >= 0, or a bound
  // that is not > 0.
  void set_poke(const Poke& p);
  const Poke& poke() const { return poke_; }
  // The poke's force on its grain now (0 when there is none).
  double poke_force() const;

  // External moves by the protocol. Each refreshes the forces at the new
  // positions and books the change of potential energy as work done on the grains.
  void move_top_wall(double y_top);
  void scale_affine(double sx, double sy);  // about y_bottom (walls) or the origin
  // Simple shear x += gamma y of a periodic box, its images made Lees-Edwards
  // (Box::shear_x += gamma H); throws Error(Scene) with walls.
  void shear_affine(double gamma);
  // Moves the top wall row along x by dx (walls only; the moduli's check).
  void shift_top_wall(double dx);

  // Settings that take effect on the next step. An experiment's live changes go
  // through Experiment::set_parameter, which validates them and keeps its
  // settings the one truth; these are the world's own, for tests and benchmarks.
  void set_law(const ContactLaw& law) { settings_.law = law; }
  void set_gamma(double gamma_n) { settings_.law.gamma_n = gamma_n; }
  void set_non_attractive(bool on) { settings_.law.non_attractive = on; }
  void set_dt(double dt) { settings_.dt = dt; }
  void set_damping_velocity(DampingVelocity d) { settings_.damping = d; }
  void set_contact_onset(ContactOnset o) { settings_.contact_onset = o; }

  const State& state() const { return s_; }
  const Box& box() const { return box_; }
  // The Verlet list (neighbour_list.hpp: the engine's own code and its tests).
  const NeighbourList& neighbours() const;
  const WorldSettings& settings() const { return settings_; }
  const StepProfile& profile() const { return profile_; }
  // The force kernel's choice (force_kernel_choice.hpp); benchmarks force one.
  ForceKernelChoice& force_kernel_choice();
  void reset_profile() { profile_ = {}; }
  const EnergyLedger& ledger() const { return ledger_; }
  const WallLoad& wall_load() const { return wall_load_; }
  double kinetic_energy() const { return kinetic_; }
  double mean_kinetic_energy() const { return s_.n_free > 0 ? kinetic_ / s_.n_free : 0.0; }
  double time() const { return time_; }
  long long steps() const { return steps_; }
  // The contacts now, computed on demand (observables, drawing).
  std::vector<Contact> contacts() const;

  Counters counters() const { return {time_, steps_, ledger_, last_dissipation_}; }

  // The ranges of free grains the step's threads take: settings().threads of them
  // with at least kParallelGrains free grains, one otherwise. A pass over grains
  // outside the world (FIRE's sums, the relaxation's force check) splits the same
  // way, so that the whole step uses the cores. part(k, begin, end) for each range.
  int grain_parts() const;
  void for_grain_parts(const std::function<void(int, int, int)>& part) const;
  // K sums of part(begin, end) (a std::array<double, K>) over the ranges, added in
  // range order: with one range, part(0, n) itself, the serial sums bit for bit.
  template <std::size_t K, class Part>
  std::array<double, K> sums_over_grains(Part&& part) const {
    if (grain_parts() == 1) return part(0, s_.n_free);
    std::vector<std::array<double, K>> each(static_cast<std::size_t>(grain_parts()));
    for_grain_parts([&](int k, int begin, int end) { each[k] = part(begin, end); });
    std::array<double, K> total = each[0];
    for (std::size_t k = 1; k < each.size(); ++k)
      for (std::size_t c = 0; c < K; ++c) total[c] += each[k][c];
    return total;
  }
  // The largest of part(begin, end) over the ranges (exact in any order).
  double max_over_grains(const std::function<double(int, int)>& part) const;

 private:
  void integrate_first_half();
  void update_neighbours();
  void compute_forces();
  void integrate_second_half();
  void correct_contact_onsets();
  // Crossing asked for and a dashpot to correct (the spring alone is continuous).
  bool onsets_corrected() const {
    return settings_.contact_onset == ContactOnset::Crossing && settings_.law.gamma_n != 0.0 && !dashpot_suspended_;
  }
  void update_walls();
  void update_observables();
  void refresh_after_move();
  // The poke's force on its grain and its energy, at the positions now.
  struct PokePull {
    double fx = 0, fy = 0, energy = 0;
  };
  PokePull poke_pull() const;
  // Adds the poke's force to its grain and its energy to t.potential.
  void add_poke(ForceTotals& t);
  [[noreturn]] void diverged(const std::string& what, int grain) const;

  // What the divergence guard remembers between steps (update_walls,
  // update_observables; world.cpp explains the checks).
  struct Guard {
    bool primed = false;            // energy_ref taken
    bool walls_seen = false;        // y_top_seen taken
    double energy_ref = 0.0;        // E_k + E_p just after the last external move (or the start)
    double dissipated_ref = 0.0;    // ledger_.dissipated then
    double energy_min = 0.0;        // least E_k + E_p since
    double work_seen = 0.0;         // ledger_.external_work when it was reset
    double omega0 = 0.0;            // sqrt(k_n / m_ij,min): the energy tolerance's scale
    long long builds_seen = -1;     // neighbour-list builds when near_wall was made
    std::vector<int> near_wall;     // free grains within one skin of a wall row then
    double y_top_seen = 0.0;        // the top row at the guard's last look
    double last_jump = 0.0;         // the top row's last move (down > 0) ...
    long long last_jump_step = -1;  // ... made before this step
  };
  Guard guard_;

  State s_;
  Box box_;
  WorldSettings settings_;
  // What the step keeps of the core's private types (world.cpp): the neighbour
  // list, the force workspace and kernel choice, the force totals, the onset
  // buffers. Behind one pointer, so that this header includes none of their
  // headers; the step takes it once per phase. A copy of the world copies it.
  struct Machinery;
  class MachineryPtr {
   public:
    MachineryPtr();
    MachineryPtr(const MachineryPtr& o);
    MachineryPtr(MachineryPtr&& o) noexcept;
    MachineryPtr& operator=(const MachineryPtr& o);
    MachineryPtr& operator=(MachineryPtr&& o) noexcept;
    ~MachineryPtr();
    Machinery& operator*() const { return *p_; }
    Machinery* operator->() const { return p_.get(); }

   private:
    std::unique_ptr<Machinery> p_;
  };
  MachineryPtr m_;
  StepProfile profile_;
  EnergyLedger ledger_;
  WallLoad wall_load_;
  Eigen::ArrayXd damp_vx_, damp_vy_;  // velocity the dashpot sees (Predicted, Corrected)
  Eigen::ArrayXd half_vx_, half_vy_;  // v(t + dt/2), kept for the corrector pass
  // contact_onset = Crossing: the positions at the start of the step, and the
  // dashpot energy the crossings found (Machinery::onsets) add.
  Eigen::ArrayXd x_prev_, y_prev_;
  double onset_dissipation_ = 0.0;
  double kinetic_ = 0.0;
  double last_dissipation_ = 0.0;
  double time_ = 0.0;
  long long steps_ = 0;
  Eigen::ArrayXd drift2_;     // each grain's squared move since the list's build (scratch)
  double max_drift2_ = 0.0;  // largest squared move since the list's build (integrate_first_half)
  // The integration's parts (for_grain_parts), with part_max_[k] for part k's result.
  template <class Part>
  void for_grain_ranges(Part&& part);
  double kinetic_sum() const;  // E_k of the free grains (sums_over_grains)
  std::vector<double> part_max_;
  double step_dt_ = 0.0;            // dt of the step in progress (step(dt))
  bool dashpot_suspended_ = false;  // set_dashpot_suspended
  Poke poke_;
};

// t_col of the pair of smallest reduced mass among free-free and free-wall pairs of
// the state (the stiffest, fastest contact): what dt is measured against.
double smallest_pair_collision_time(const State& s, const ContactLaw& law);

// The reduced-mass extremes among the pairs a state can form (free-free and
// free-wall; wall-wall pairs never interact).
void reduced_mass_range(const State& s, double& m_ij_min, double& m_ij_max);

}  // namespace granular
