// FIRE, the fast inertial relaxation engine (Bitzek, Koskinen, Gaehler, Moseler &
// Gumbsch, Phys. Rev. Lett. 97, 170201, 2006), as the relaxation of the protocol
// (protocol.relaxation = "fire", or after the dashpot in the default
// "dashpot-fire"; "dashpot" alone is the seed's MD).
//
// Design note.
// - What is relaxed. FIRE minimises the springs' energy E_p = 1/2 k_n sum delta^2
//   at fixed walls: while FIRE runs the world's dashpot is suspended
//   (World::set_dashpot_suspended), because FIRE brings its own dissipation and a
//   dashpot would fight its inertial descent (and make P = F.v see a force that is
//   not -grad E_p). A state FIRE calls relaxed is force-balanced under the springs
//   alone; the dashpot force vanishes at rest, so it is a relaxed state of the same
//   model, which the measurement then reads with the full law (gamma_n included).
//   gamma_n still acts everywhere else: on the approach to nu_start (which FIRE never
//   runs: it is not relaxed, see Experiment) and in every force refresh after a
//   wall move.
// - The step. Velocity Verlet as World::step, with FIRE's own dt (the scene's dt
//   stays in World::settings()). After each MD step that is not yet relaxed
//   (Bitzek's order: MD step, convergence check, then F1 - F4):
//     F1  P = sum_i F_i . v_i
//     F2  v <- (1 - alpha) v + alpha |v| F^           (mass-weighted, below)
//     F3  P > 0 for more than n_min steps: dt <- min(f_inc dt, dt_max), alpha <- f_alpha alpha
//     F4  P <= 0: dt <- f_dec dt, v <- 0, alpha <- alpha_start
//   The norms and the direction are taken in mass-weighted coordinates
//   (u_i = sqrt(m_i) v_i, g_i = F_i / sqrt(m_i)): v <- (1 - alpha) v + alpha
//   (|u| / |g|) F / m. For equal masses this is Bitzek's rule; with the
//   polydisperse masses here it makes the mixing never raise the kinetic energy
//   (|u'| <= |u|), so what F2 and F4 take out is a dissipation, booked into the
//   ledger's E_diss (World::blend_velocities) and the residual stays the
//   integrator's error.
// - Parameters: FIRE 2.0's defaults (Guenole et al., Comput. Mater. Sci. 175,
//   109584, 2020): n_min = 20, f_inc = 1.1, f_dec = 0.5, alpha_start = 0.25,
//   f_alpha = 0.99, dt_max = 10 dt, dt_min = 0.02 dt (FireParameters,
//   protocol.fire.*). With the default dt = t_col/50 of the smallest pair, dt_max
//   = t_col/5 of that pair (0.63 sqrt(m_ij/k_n) undamped), below the scene's stability
//   bound without a dashpot, 0.8 sqrt(m_ij,min/k_n) (stability.hpp). A dt_max at
//   or above that bound is capped below it, with a warning (Relaxer).
//   FIRE restarts (dt, alpha, counters) at every compression.
// - When it stops is not FIRE's business: the relaxation around it (relaxation.hpp)
//   decides, with the rest certificate (rest.hpp) or the seed's kinetic criterion.
// - FIRE's inertia (with_uniform_inertia, below). A minimiser's masses are a
//   device: the minimum it reaches is a property of E_p alone. With the model's
//   masses (here the area rule, a factor 11 between the lightest and the heaviest
//   grain of the teaching scene) FIRE's step is set by the lightest pair while its
//   slowest modes move the heaviest grains, so it needs up to sqrt(11) times more
//   steps than one inertia for all. The jamming finder and an ensemble's states above nu_J,
//   which only minimise, therefore run FIRE with every free grain at the mean free
//   mass and a time step scaled to keep dt / t_col of the smallest pair (less than
//   half the steps on `granular jam teaching`; README, Rest). Sweeps keep the
//   model's masses: their states are the dynamics' (dashpot-fire hands FIRE a
//   packing the dashpots chose) and the GUI shows that motion.
// - Checkpoints save FIRE's progress (dt, alpha, counters), so a run resumed in the
//   middle of a minimisation continues it bit for bit.
#pragma once

#include <cmath>

#include "granular/fire_parameters.hpp"
#include "granular/stability.hpp"
#include "granular/world.hpp"

namespace granular {

class FireRelaxation {
 public:
  // Throws Error(Scene) listing every problem of `p` (FireParameters::validate) or
  // of dt.
  FireRelaxation(const FireParameters& p, double dt);

  // A new minimisation from the state the world is in: dt = the given one (the
  // scene's), dt_max = dt_max_factor dt (at most dt_max_cap), dt_min =
  // dt_min_factor dt, alpha = alpha_start, counters zeroed.
  void restart(double dt, double dt_max_cap = INFINITY);

  // One MD step of the world with FIRE's dt, the dashpot suspended.
  void step(World& w);
  // F1 - F4 on the world as the last step left it.
  void update(World& w);

  // Simulated time since the restart or the last velocity reset, whichever is later.
  double time_since_reset() const { return since_reset_; }

  double dt() const { return dt_; }
  double dt_max() const { return dt_max_; }
  double alpha() const { return alpha_; }
  long long resets() const { return resets_; }  // F4 events since the restart
  const FireParameters& parameters() const { return p_; }

  // Everything restart() resets, for checkpoints.
  struct Progress {
    double dt = 0, dt_max = 0, dt_min = 0, alpha = 0;
    long long positive_steps = 0, resets = 0, steps = 0;
    double since_reset = 0;
  };
  Progress progress() const {
    return {dt_, dt_max_, dt_min_, alpha_, positive_steps_, resets_, steps_, since_reset_};
  }
  void restore(const Progress& p);

  // The largest net force on a free grain.
  static double max_force(const World& w);

 private:
  FireParameters p_;
  double dt_ = 0, dt_max_ = 0, dt_min_ = 0, alpha_ = 0;
  long long positive_steps_ = 0;  // consecutive steps with P > 0
  long long resets_ = 0;
  long long steps_ = 0;           // since the restart
  double since_reset_ = 0;
};

// The largest squared net force on a free grain (0 with none), over the world's
// grain ranges: the relaxation's cheap per-step check, and max_force's square.
double max_force2(const World& w);

// A world for minimising: w's configuration at rest (v = 0) with every free grain
// at the mean free mass, its time step dt sqrt(m_ij,min' / m_ij,min) (the same
// fraction of the smallest pair's collision time as w's), and the stability of
// those masses for the Relaxer. Walls keep theirs (they do not move).
struct UniformInertia {
  World world;
  StabilityInfo stability;
};
UniformInertia with_uniform_inertia(const World& w);

// The minimised configuration back in the model: `model`'s masses and settings,
// the positions of `minimised`, at rest (v = 0).
World with_model_inertia(const World& minimised, const World& model);

}  // namespace granular
