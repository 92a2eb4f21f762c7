// The mechanics of one state at rest, as the command line, the ensemble and the
// GUI report it: the moduli (moduli.hpp), the lowest modes or the whole
// spectrum (spectrum.hpp), D(omega) and omega*.
//
// Design note: the polish. Linear response describes a minimum of E_p. A state
// the sweeps call at rest (|net force| <= 1e-3 of the mean contact force) can sit
// on the flank of a soft valley, where its lowest omega^2 is too small and its
// moduli can come out negative (docs/mechanics.md, "Polish against error", has
// one). So the mechanics are measured on a copy relaxed on by FIRE (one inertia)
// to rest_tolerance, whose positions the numbers then describe.
#pragma once

#include <cmath>
#include <string>

#include "granular/moduli.hpp"
#include "granular/settings.hpp"
#include "granular/spectrum.hpp"

namespace granular {

class World;

struct MechanicsOptions {
  int modes = 1;          // lowest non-trivial modes to find (0: none, so no lowest_eigenvalue)
  bool spectrum = false;  // the whole spectrum (backbones up to kFullSpectrumGrains), for D(omega) and omega*
  bool mode_vectors = true;
  // With `spectrum`: each mode's participation ratio, which needs the
  // eigenvectors; false with mode_vectors false: eigenvalues only (for D(omega)
  // and omega*), in about half the time.
  bool participation = true;
  // With `spectrum`: D(omega) and omega* from inertia counts
  // (density_of_states_by_counting) instead of the eigenvalues, for any
  // backbone; the modes are then the lowest `modes` only. The ensemble's choice:
  // at 2000 grains 0.3 s against 18 s.
  bool count_modes = false;
  ModuliSolver solver = ModuliSolver::Auto;
  // The force balance the state is relaxed on to first (relative, as
  // protocol.force_tolerance, with its floor of 1e-6); 0: measured as it is.
  double rest_tolerance = 1e-7;
  // The force below which a contact holds no load: the scene's protocol.force_floor.
  double force_floor = ProtocolSettings{}.force_floor;
  long long max_polish_steps = 2'000'000;
};

struct Mechanics {
  ElasticModuli moduli;
  Spectrum modes;               // the lowest `modes` (or every one with `spectrum`)
  double lowest_eigenvalue = NAN;  // omega^2 of the lowest non-trivial mode
  long long negative_modes = 0;
  DensityOfStates dos;          // with `spectrum`
  std::string dos_method;       // how D(omega) was made: the eigenvalues or inertia counts
  double omega_star = NAN;      // with `spectrum`
  long long polish_steps = 0;   // FIRE steps of the polish (0: it was at rest_tolerance already)
  double force_balance = NAN;   // max |net force| / <f> on the backbone of the state measured
  double z_rattler_free = NAN;
  double isostatic_excess = NAN;  // backbone bonds less what rigidity needs (rest.hpp); NaN without a backbone
  std::string note;             // why a number is missing or what is odd (unstable, no backbone)
};

// Of the world's state, polished (above), with its masses (they set the modes,
// not the moduli). Throws Error(Scene) when the backbone has fewer non-trivial
// modes than asked (lowest_modes; with no backbone there are none to find),
// Error(Relaxation) when the polish does not reach rest_tolerance.
Mechanics measure_mechanics(const World& w, const MechanicsOptions& options = {});

}  // namespace granular
