// One member of an ensemble: a scene at one seed and one size, taken through
// the certified sweep, the jamming finder, and a series of compressions above
// its own jamming point; and the ensemble's summary over its members.
//
// Design note. After O'Hern et al. (PRE 68, 011306, 2003): each member is
// measured from its own nu_J. The sweep (the scene's protocol; FIRE alone runs
// with one inertia, experiment.hpp) brackets the jamming point from below, and
// the finder decompresses its first jammed state to JamOptions::tolerance
// (jamming.hpp, From a sweep; a sweep that never jams hands over its last state,
// and the finder probes on up from it); the
// state at nu_J (certified) is then compressed affinely to nu_J + dnu for a
// log-spaced dnu series, each state from the one before and relaxed by FIRE to
// certified rest (with the finder's uniform inertia, fire.hpp), and each gives
// Z_rf and P. Z_c and P_J are the member's own
// Z_rf and P at nu_J, and the two power laws (power_law.hpp) are fitted to what
// compression adds to them: Z_rf - Z_c and P - P_J against dnu. The state at nu_J
// already holds a small pressure (the bracket is `tolerance` wide, and a finite
// packing jams with a finite jump), which at dnu = 1e-4 is most of P and would
// flatten the fit of P itself; P_J -> 0 with the tolerance and N, so both are the
// same law (Z_rf - Z_c ~ dnu^beta, P ~ dnu^psi); the sweep (the scene's own protocol) gives nu_c by onset and
// by the pressure fit (nu_c.hpp), the quantities the program shows live.
// A size N scales the box width by sqrt(N / N_scene) and the grain count to N,
// so a periodic box keeps its aspect and a walled one its height at a given nu.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "granular/jamming.hpp"
#include "granular/measurement.hpp"
#include "granular/nu_c.hpp"
#include "granular/power_law.hpp"
#include "granular/settings.hpp"

namespace granular {

inline constexpr int kMinMemberGrains = 10;

struct EnsembleMember {
  std::uint64_t seed = 1;
  int grains = 0;  // 0: the scene's own count
};

struct EnsembleOptions {
  double tolerance = 1e-4;  // of the jamming finder, in nu
  // Distances above nu_J of the compression series, increasing.
  std::vector<double> dnu = {1e-4, 3.162e-4, 1e-3, 3.162e-3, 1e-2, 3.162e-2};
  std::vector<std::string> validate() const;
};

// One state of the compression series above nu_J.
struct AbovePoint {
  double dnu = 0.0, nu = 0.0;
  double z_rattler_free = 0.0, pressure = 0.0, isostatic_excess = NAN;
  long long relax_steps = 0;
};

struct MemberResult {
  EnsembleMember member;
  int grains = 0;  // the count it ran with
  double nu_j = NAN, nu_unjammed = NAN;
  double z_c = NAN, excess_at_j = NAN, pressure_at_j = NAN;
  NuCEstimate sweep;                // nu_c by onset and by the pressure fit
  std::vector<Measurement> rows;    // the sweep's states (the results CSV)
  std::vector<AbovePoint> above;    // the compression series
  PowerFit beta, psi;               // this member's fits
  PowerFit beta_iso;                // isostatic_excess ~ dnu^beta_iso (excess_series)
  long long steps = 0;              // MD steps of all three parts
  double seconds = 0.0;
  std::string commit;               // the build that computed it (build_info.hpp)
};

// The scene for one member: its seed (grains.radii.seed) and size. Throws
// Error(Scene) naming grains.count when N is outside what the scene allows.
Settings member_settings(const Settings& scene, const EnsembleMember& m);

// Thrown by run_member when `stop` was set: nothing of the member is kept.
struct MemberInterrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};

// Runs one member to the end. `stop`, when set, is polled between slices (a
// few milliseconds apart): true ends the run with MemberInterrupted. Throws Error
// as the sweep, the finder and the relaxations do.
MemberResult run_member(const Settings& scene, const EnsembleMember& m, const EnsembleOptions& o,
                        const std::atomic<bool>* stop = nullptr);

// The Z_rf - Z_c and P - P_J series of a member against dnu, for the fits.
PowerSeries beta_series(const MemberResult& r);
PowerSeries psi_series(const MemberResult& r);
// The contacts above the isostatic count (isostatic_excess, rest.hpp) against
// dnu: N' (Z_rf - Z_iso) / 2, N' the backbone's grains and Z_iso the constraint
// count's own Z (4 in a periodic box less 4/N' for the two translations, less
// the wall contacts' share with walls). N' grows by 2-3 % over the series as
// compression cages rattlers, so this count's exponent is that of Z_rf - Z_iso
// to within about 0.01. Z_rf - Z_c instead subtracts the excess the state at
// nu_J already holds (the bracket's width, the finite size), which bends the
// small-dnu points down and steepens that fit. O'Hern et al.'s Z - Z_c ~
// dnu^(1/2) is this one. A point with no excess (0 contacts above) has no
// logarithm and is left out of the fit (PowerFit::left_out counts it).
PowerSeries excess_series(const MemberResult& r);

// One size's summary.
struct EnsembleSummary {
  int grains = 0, members = 0;
  double nu_j_mean = NAN, nu_j_sd = NAN;    // the finder's nu_J
  double nu_c_mean = NAN, nu_c_sd = NAN;    // the sweep's combined nu_c, over members that found one
  int nu_c_members = 0;
  double z_c_mean = NAN, z_c_sd = NAN;
  PooledFit beta, psi, beta_iso;
};
EnsembleSummary summarise(const std::vector<MemberResult>& same_size, int resamples = 1000);

}  // namespace granular
