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
//   The mechanics (mechanics.hpp). Each state above nu_J is also measured as
// `granular moduli --above-jam` measures it: with the scene's masses, polished on
// to a force balance of 1e-7, B, G_simple and G_pure (periodic) or the wall
// stiffnesses (walls), the lowest mode, and D(omega) with omega* from inertia
// counts (density_of_states_by_counting: the bins the eigenvalues give, for a
// sparse factorisation per bin edge). The summary's G is the shear modulus
// averaged over the directions of shear, (G_simple + G_pure) / 2 (the two
// diagonal elements of the deviatoric stiffness, equal in an isotropic medium);
// between walls it is the wall's shear stiffness and B its normal stiffness. A
// finite packing in a fixed box can have G < 0 (Dagois-Bohy et al., PRL 109,
// 095703, 2012): kept and counted, never clipped, so the exponents of G, B and
// omega* are fitted to the members' means at each dnu (fit_means, power_law.hpp),
// whose bootstrap over the members gives the error as for beta and psi. omega*
// (spectrum.hpp: where D(omega) falls to half its plateau) of one state of a
// few hundred grains is often not resolved: D is on its plateau from the
// lowest mode up. So the summary's omega* is that of D(omega) added up over the
// members at each dnu, bootstrapped over the members as well, and beside it
// the fit of the members' own resolved values.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include <functional>

#include "granular/jamming.hpp"
#include "granular/measurement.hpp"
#include "granular/nu_c.hpp"
#include "granular/power_law.hpp"
#include "granular/settings.hpp"
#include "granular/spectrum.hpp"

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

// The bins of D(omega) (density_of_states at kDosBinsPerDecade) on the grid
// omega = 10^(k / kDosBinsPerDecade) that every state shares, so members' counts
// add up bin by bin.
inline constexpr int kDosBinsPerDecade = 8;
struct ModeCounts {
  int first_bin = 0;             // k of the lowest bin's lower edge
  std::vector<long long> count;  // stable modes per bin from there up
};
ModeCounts mode_counts(const DensityOfStates& d);
// D(omega) of the counts added up (each state's modes weighted alike).
DensityOfStates pooled_density_of_states(const std::vector<const ModeCounts*>& counts);

// One state of the compression series above nu_J.
struct AbovePoint {
  double dnu = 0.0, nu = 0.0;
  double z_rattler_free = 0.0, pressure = 0.0, isostatic_excess = NAN;
  long long relax_steps = 0;
  // Its mechanics (measure_mechanics of the state with the scene's masses).
  int backbone = 0;
  double bulk = NAN, shear_simple = NAN, shear_pure = NAN;         // periodic (NaN between walls)
  double wall_normal_stiffness = NAN, wall_shear_stiffness = NAN;  // walls, per unit length (NaN periodic)
  double lowest_eigenvalue = NAN;  // omega^2 of the lowest non-trivial mode
  long long negative_modes = 0;    // unstable directions (a saddle), counted
  double omega_star = NAN;         // NaN with too few bins below D's peak
  ModeCounts modes;                // D(omega)'s counts
  long long polish_steps = 0;
  double mechanics_seconds = 0.0;  // polish, moduli and spectrum
  std::string mechanics_note;      // measure_mechanics' note ("" when nothing is odd)
  // The summary's moduli: periodic (G_simple + G_pure) / 2 and B, walls the
  // wall's shear and normal stiffness.
  double shear(bool periodic) const;
  double compression(bool periodic) const;
  // Whether omega* is resolved: omega_star() gives the lowest bin's centre when
  // D(omega) is on its plateau from the lowest mode on, so omega* lies at or
  // below that mode (a finite box's lowest frequency), a bound and not a value.
  bool omega_star_resolved() const;
};

struct MemberResult {
  EnsembleMember member;
  int grains = 0;  // the count it ran with
  bool periodic = true;  // which moduli the states have (AbovePoint)
  double nu_j = NAN, nu_unjammed = NAN;
  double z_c = NAN, excess_at_j = NAN, pressure_at_j = NAN;
  NuCEstimate sweep;                // nu_c by onset and by the pressure fit
  std::vector<Measurement> rows;    // the sweep's states (the results CSV)
  std::vector<AbovePoint> above;    // the compression series
  PowerFit beta, psi;               // this member's fits
  PowerFit beta_iso;                // isostatic_excess ~ dnu^beta_iso (excess_series)
  long long steps = 0;              // MD steps of all three parts (the mechanics' polish too)
  double seconds = 0.0;
  double mechanics_seconds = 0.0;   // of those, the mechanics of the states above nu_J
  std::string commit;               // the build that computed it (build_info.hpp)
  std::string machine;              // where: the processor and the host's name
};

// The scene for one member: its seed (grains.radii.seed) and size. Throws
// Error(Scene) naming grains.count when N is outside what the scene allows.
Settings member_settings(const Settings& scene, const EnsembleMember& m);

// Thrown by run_member when `stop` was set: nothing of the member is kept.
struct MemberInterrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};

// Runs one member to the end. `stop`, when set, is polled between slices (a
// few milliseconds apart) and between the mechanics of two states: true ends the
// run with MemberInterrupted. `measured`, when given, sees each state above nu_J
// that the mechanics measured (the scene's masses) with its point. Throws Error
// as the sweep, the finder, the relaxations and the mechanics' polish do.
using AboveObserver = std::function<void(const AbovePoint&, const World&)>;
MemberResult run_member(const Settings& scene, const EnsembleMember& m, const EnsembleOptions& o,
                        const std::atomic<bool>* stop = nullptr, const AboveObserver& measured = {});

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
// The moduli against dnu (AbovePoint::shear, compression), their ratio, and
// omega*; NaN where a state has none (fit_means leaves it out).
PowerSeries shear_series(const MemberResult& r);
PowerSeries compression_series(const MemberResult& r);
PowerSeries shear_ratio_series(const MemberResult& r);
PowerSeries omega_star_series(const MemberResult& r);  // the resolved omega* only
// omega* of D(omega) added up over the members' states at the k-th dnu (as
// Silbert et al. read omega* off D averaged over packings); NaN when not
// resolved (as AbovePoint::omega_star_resolved) or no member has modes there.
double pooled_omega_star(const std::vector<const MemberResult*>& members, std::size_t k);

// One size's summary.
struct EnsembleSummary {
  int grains = 0, members = 0;
  double nu_j_mean = NAN, nu_j_sd = NAN;    // the finder's nu_J
  double nu_c_mean = NAN, nu_c_sd = NAN;    // the sweep's combined nu_c, over members that found one
  int nu_c_members = 0;
  double z_c_mean = NAN, z_c_sd = NAN;
  PooledFit beta, psi, beta_iso;
  // The mechanics (AbovePoint): fits of the members' means at each dnu.
  bool periodic = true;               // B and G, or the wall stiffnesses
  PooledFit shear, compression;       // G ~ dnu^gamma, B ~ dnu^(~0): the members' means
  // omega* ~ dnu^x: of the pooled D(omega) at each dnu (pooled_omega_star), and
  // of the members' means of their own resolved omega*.
  PooledFit omega_star, omega_star_seeds;
  PowerSeries omega_star_pooled;      // the pooled omega* at each dnu (NaN: unresolved)
  long long omega_star_unresolved = 0;  // states whose own omega* is not resolved (or NaN)
  long long floppy = 0;               // states with no backbone (every modulus 0 by definition)
  double bulk_mean = NAN, bulk_sd = NAN;  // B over every state above nu_J
  double bulk_ratio = NAN;            // the largest over the smallest of B's means at each dnu
  long long states = 0;               // states above nu_J, all members
  long long shear_negative = 0;       // with the summary's G < 0
  long long shear_simple_negative = 0, shear_pure_negative = 0;  // periodic
  long long unstable = 0;             // with a negative eigenvalue (a saddle)
  double mechanics_seconds = 0.0;     // summed over the members
};
EnsembleSummary summarise(const std::vector<MemberResult>& same_size, int resamples = 1000);

}  // namespace granular
