// The jamming point of one packing, found by bisection (after O'Hern, Silbert, Liu
// & Nagel, PRE 68, 011306, 2003).
//
// Design note. A packing R (a state at rest) is scaled affinely to a trial
// packing fraction (walls: y about the bottom row with the top row; periodic: both
// periods), relaxed to certified rest with FIRE, and asked whether it is jammed:
// a rigid backbone (isostatic_excess >= 0, rest.hpp) holding a pressure above
// protocol.force_floor. Below the jamming point FIRE takes every overlap away and
// nothing holds a load.
//   Probing. Trials at nu_R + k step (k = 0, +-1, ...: a grid anchored at R's own
//   nu), from `start_nu`'s grid point, every one started from R. From an unjammed
//   start the scan goes up to the first jammed point; from a jammed one it goes
//   down through every grid point to the window's low end and keeps the lowest
//   jammed point. Either way the search goes on from the lowest jammed grid point,
//   whichever side it came from (expanded copies of R below its own nu hold no
//   load; near nu_J the answer can change more than once, and the lowest change is
//   the jamming point).
//   Decompression. From then on every trial starts from the newest jammed state
//   at rest, scaled down: the packing found jammed is followed down to where it
//   loses rigidity, the jamming point of that packing as P -> 0 (Goodrich, Liu &
//   Nagel, PRL 109, 095704, 2012, prepare jammed packings and decompress them).
//   Descend: one step below it (and on down while still jammed, each jammed state
//   becoming the start) to an unjammed trial; Bisect: the midpoint of the bracket,
//   from the newest jammed state, until the bracket is narrower than `tolerance`.
//   nu_J is the upper end: the least nu found jammed, whose state (certified) is
//   the result. Why down and not up: a trial from a jammed state only opens
//   contacts or shortens overlaps of a network already at rest, and relaxes in a
//   few thousand steps where a compression from an unjammed state must find a new
//   network (critical slowing down): `granular jam teaching` took 206277 steps
//   bisecting up from the unjammed state (ef5a05e), 74533 now. A decompressed
//   packing unjams a little above the nu where compression from below first jams
//   it (hysteresis, a few 1e-4 here).
//   From a sweep (JamOptions::from_jammed). A sweep that compresses each state from
//   the one before has bracketed the jamming point on its own grid already. Given
//   its first jammed state as R, the finder skips the probing and descends from R
//   by `step` (the sweep's last unjammed nu). R must be jammed (the constructor
//   says so otherwise).

//   Speculation (JamOptions::threads = 2). Which trial comes next is known before
//   the running one ends on one branch: descending or bisecting, if it is
//   unjammed, the next starts from the same state at the midpoint above it; in the
//   probing, an unjammed probe (a jammed one, scanning down) is followed by the
//   next grid point from R. A second thread runs that trial, and then its own successor on
//   the same branch, while the current one relaxes; when the search takes that
//   branch the trial is already under way, otherwise it is dropped. Every trial is
//   a function of its start and its nu alone, so the trials, nu_J and the state
//   there are the one-thread search's bit for bit (tests/engine/test_rest.cpp);
//   steps() counts the trials the search used, as one thread would.

//   Inertia. Trials are minimisations, so they run FIRE with every free grain at
//   the mean free mass (with_uniform_inertia, fire.hpp): fewer steps, the same
//   minima. The state at nu_J is handed back with the scene's masses, at rest.

// The finder advances in slices like Experiment, so the command line, the GUI's
// engine thread and tests can drive it and stop anywhere.
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "granular/fire.hpp"
#include "granular/measurement.hpp"
#include "granular/relaxation.hpp"
#include "granular/settings.hpp"
#include "granular/stability.hpp"
#include "granular/world.hpp"

namespace granular {

class ThreadPool;  // private to the core: the speculative trials' two threads

// Scales w affinely to packing fraction nu = free_area / area (walls: y about
// the bottom row with the top row, the height between the rows' surfaces; periodic:
// both periods): the finder's trial, and an ensemble's compressions above nu_J.
void compress_affinely_to(World& w, double nu, double free_area);

// The finder's verdict on a state at rest: a rigid backbone (rest.hpp) holding a
// pressure above force_floor (protocol.force_floor). What the sweeps that hand
// the finder its start (ensemble.cpp) test their rows with too.
bool is_jammed(const Measurement& m, bool periodic, double force_floor);

// The narrowest bracket the bisection can reach at nu (8 steps of a double there:
// the midpoint of two neighbours is one of them), and the refusal of a tolerance
// below it ("" when it is fine).
double finest_jam_tolerance(double nu);
std::string tolerance_resolution_problem(double tolerance, double nu);

struct JamOptions {
  double tolerance = 1e-4;  // stop when nu_jammed - nu_unjammed <= tolerance
  double nu_low = 0.5;      // the search never goes below or above these
  double nu_high = 0.95;
  double start_nu = NAN;    // first probe (its grid point); NaN: R's own nu
  double step = 0.01;       // probe spacing, and the first step down from a jammed state
  // R is jammed at rest: no probes, the search descends from it (From a sweep,
  // above). Excludes start_nu.
  bool from_jammed = false;
  // FIRE with one inertia for all grains (with_uniform_inertia, fire.hpp); false:
  // the scene's masses, the baseline bench_certified times the default against.
  bool uniform_inertia = true;
  // 2: a second thread runs the next trial ahead on one branch (Speculation,
  // above); the same result as 1. Needs engine.threads = 1 (worlds without a pool).
  int threads = 1;

  // Every problem, each naming the option, the value and the fix.
  std::vector<std::string> validate() const;
};

struct JamTrial {  // one relaxation, for progress and the report
  double nu = 0.0;
  bool jammed = false;
  long long steps = 0;
  double pressure = 0.0, z_rattler_free = 0.0, isostatic_excess = NAN;
};

class JammingFinder {
 public:
  // R: a world at rest (the reference), with the scene's settings and stability.
  // Throws Error(Scene) for bad options or a reference outside the window.
  JammingFinder(const Settings& settings, const StabilityInfo& stability, const World& reference,
                const JamOptions& options);
  // Out of line, where the thread pool is complete.
  ~JammingFinder();
  JammingFinder(JammingFinder&&);
  JammingFinder& operator=(JammingFinder&&);

  // At most max_steps steps of relaxation; true when the search has ended.
  // Throws Error(Relaxation) when a trial does not reach rest, Error(Scene) when
  // the window holds no jamming point (naming which end to move and how).
  bool advance(long long max_steps);
  bool done() const { return done_; }

  // The bracket so far (NaN until each end is known) and the trial running now.
  double nu_unjammed() const { return nu_unjammed_; }
  double nu_jammed() const { return nu_jammed_; }
  double trial_nu() const { return main_.nu; }
  const std::vector<JamTrial>& trials() const { return trials_; }
  long long steps() const { return steps_ + (main_.finished ? 0 : main_.steps); }
  // Steps of speculative trials the search did not take (threads = 2).
  long long discarded_steps() const { return discarded_steps_; }

  // After done(): nu_J, the certified state there (the scene's masses and step, v =
  // 0) and its measurement (its kinetic energy is FIRE's, with the uniform inertia).
  double nu_j() const { return nu_jammed_; }
  const World& jammed_state() const { return *jammed_; }
  const Measurement& at_jamming() const { return at_jamming_; }
  double reference_nu() const { return reference_nu_; }

 private:
  struct Trial {
    double nu = NAN;
    long long base = -1;  // generation of the start state (base_generation_)
    std::unique_ptr<World> world;
    std::unique_ptr<Relaxer> relaxer;
    long long steps = 0;
    bool finished = false;
    std::exception_ptr error;  // why it could not reach rest; raised when the search takes it
  };

  void begin_trial(double nu);
  // The search goes on down from a jammed state at rest (Decompression, above).
  void descend_from(std::unique_ptr<World> jammed, const Measurement& m, double nu);
  // One step below nu, or the window's-low-end error.
  void descend_or_fail(double nu, const Measurement& m);
  void set_base(std::unique_ptr<World> base);
  Trial start_trial(double nu) const;
  // At most max_steps steps of t, fewer once *stop is set; the steps it took.
  long long run_trial(Trial& t, long long max_steps, const std::atomic<bool>* stop = nullptr) const;
  void finish_trial();
  // The trial after `t` on the branch the search can foresee (none: NaN), with
  // `ahead` trials of the chain before it assumed to have taken that branch too.
  double foreseen_after(double nu, std::size_t ahead) const;
  Trial* speculation();
  double nu_of(const World& w) const;
  double grid_point(long long k) const;

  Settings settings_;   // protocol.relaxation forced to FIRE
  StabilityInfo stability_;  // of the uniform inertia
  JamOptions options_;
  std::unique_ptr<World> reference_, base_, jammed_;  // base_: trials start from it
  std::unique_ptr<World> lowest_jammed_;  // scanning down: the lowest jammed probe so far
  Measurement lowest_jammed_at_;
  std::unique_ptr<World> model_;     // R as given (uniform inertia): the masses jammed_state() gets back
  long long base_generation_ = 0;
  Trial main_;                 // the trial the search is waiting for
  std::vector<Trial> ahead_;   // speculative: ahead_[k] follows ahead_[k - 1] (main_ for k = 0)
  std::unique_ptr<ThreadPool> pool_;
  double free_area_ = 0.0, reference_nu_ = 0.0;
  double nu_unjammed_ = NAN, nu_jammed_ = NAN;
  long long steps_ = 0, discarded_steps_ = 0;
  long long probe_ = 0;  // grid index of the probe running or last run
  long long low_index_ = 0;  // the lowest grid index inside the window
  long long lowest_jammed_index_ = 0;
  bool scanning_down_ = false;
  enum class Phase { Probe, Descend, Bisect } phase_ = Phase::Probe;
  bool done_ = false;
  std::vector<JamTrial> trials_;
  Measurement at_jamming_;
};

// The states nu_J + dnu above a jamming point (O'Hern et al. 2003): the state at
// nu_J compressed affinely to each nu_J + dnu in turn, each from the one before,
// and relaxed by FIRE to certified rest with one inertia for every grain
// (with_uniform_inertia): what an ensemble member measures above its own nu_J,
// and `granular moduli --above-jam`.
class CompressionAboveJamming {
 public:
  // jammed: the finder's state at nu_J (at rest); protocol: the scene's, run as
  // FIRE with the certified rest.
  CompressionAboveJamming(const World& jammed, double nu_j, const ProtocolSettings& protocol);
  // Compresses to nu_J + dnu and relaxes; poll() every 4096 steps (it may throw
  // to stop). Returns the relaxation's steps; throws Error(Relaxation), its
  // message starting with `who`, after protocol.max_relax_steps.
  long long advance_to(double dnu, const std::function<void()>& poll, const std::string& who);
  // The state now, with one inertia (masses do not change a minimum).
  const World& world() const { return minimiser_.world; }
  const ProtocolSettings& protocol() const { return protocol_; }
  double nu_j() const { return nu_j_; }

 private:
  ProtocolSettings protocol_;
  UniformInertia minimiser_;
  Relaxer relaxer_;
  double nu_j_ = 0.0, free_area_ = 0.0;
};

}  // namespace granular
