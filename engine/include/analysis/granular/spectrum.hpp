// The vibrational spectrum of a state at rest: eigenmodes of the mass-weighted
// dynamical matrix D = M^-1/2 H M^-1/2 over the backbone (docs/mechanics.md).
//
// Design note. D's eigenvalues are the squared frequencies omega^2 (k_n / m in the
// model's units: omega in 1 / t0), its eigenvectors e the modes; a grain's
// displacement in a mode is e_i / sqrt(m_i). The lowest K come from shift-invert
// Lanczos (Spectra) about a shift just below 0 on the sparse matrix, factorised
// once (the moduli's solver); the whole spectrum from a dense symmetric
// eigensolver (Eigen), for backbones up to kFullSpectrumGrains. In a periodic box
// the two translations are zero modes: they are found with the others and
// removed (the two modes with the most weight on uniform translation; without
// eigenvectors the two eigenvalues nearest 0), so mode 0
// is the lowest non-trivial one. A negative omega^2 is an unstable direction,
// kept and counted (the factorisation's inertia), its omega written as
// -sqrt(-omega^2). The participation ratio (sum |e_i|^2)^2 / (N' sum |e_i|^4)
// tells an extended mode (of order 1) from one localised on a few grains (~1/N').
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "granular/contact.hpp"
#include "granular/state.hpp"

namespace granular {

// The backbone's Hessian (hessian.hpp, beside the analysis sources): built and
// read by the engine; a program asks for the modes of a state (state_modes).
struct Hessian;

inline constexpr int kFullSpectrumGrains = 4000;

struct Spectrum {
  std::vector<int> grains;           // slot -> free grain (the Hessian's)
  std::vector<double> eigenvalues;   // omega^2, ascending, the trivial modes removed
  std::vector<double> participation; // per mode
  Eigen::MatrixXd displacements;     // 2 N' x modes: (x, y) of each slot, each column of unit norm; empty when not asked
  long long negative_modes = 0;      // eigenvalues of D below 0 (all of them, not only those listed)
  int trivial_removed = 0;           // 2 in a periodic box
  bool full = false;                 // every mode, not only the lowest
  std::string method;
  double seconds = 0.0;
  // omega of mode k: sqrt(omega^2), or -sqrt(-omega^2) for an unstable mode.
  double omega(std::size_t k) const;
};

// The lowest `count` non-trivial modes. Throws Error(Scene) when count exceeds the
// backbone's non-trivial degrees of freedom (naming both).
Spectrum lowest_modes(const State& s, const Box& box, const Hessian& h, int count, bool vectors = true);
// Every mode; throws Error(Scene) above kFullSpectrumGrains backbone grains.
// The participation ratios need the eigenvectors; with neither vectors nor
// participation only the eigenvalues are computed (participation NaN), in about
// half the time, and in a periodic box the two translations removed are the two
// eigenvalues nearest 0.
Spectrum full_spectrum(const State& s, const Box& box, const Hessian& h, bool vectors = true,
                       bool participation = true);

// The modes of a state from its contacts: the Hessian over the backbone that
// find_rattlers leaves, then the lowest `count` modes (lowest_modes), or every
// mode without a count (full_spectrum).
Spectrum state_modes(const State& s, const Box& box, const std::vector<Contact>& contacts, double k_n,
                     std::optional<int> count, bool vectors);

// Runs the dense eigensolver's BLAS on `threads` threads where that BLAS is
// OpenBLAS (the one Debian links here); false with another BLAS, which is left
// as it is. Process-wide: for a caller that already runs one solve per core (an
// ensemble's members), where OpenBLAS's own threads only contend: on 2 busy
// cores one 2000-row solve took 3.6 s with its default threads and 0.73 s
// with one.
bool set_dense_solver_threads(int threads);

// D(omega) on log-spaced bins: the fraction of modes per unit omega, so that
// sum D d(omega) = 1 over the stable modes.
struct DensityOfStates {
  std::vector<double> lower, upper, centre;  // bin edges and geometric centres
  std::vector<double> density;
  std::vector<long long> count;
};
DensityOfStates density_of_states(const Spectrum& sp, int bins_per_decade = 8);

// The same D(omega) without a single eigenvalue, for any backbone: the modes
// below a bin edge omega_e are the negative pivots of LDL^T(D - omega_e^2 I)
// (Sylvester's law of inertia; one sparse factorisation per edge, the ordering
// analysed once), less those below omega = 1e-5 (the negative and the trivial
// modes: a mode that soft is not in D). The lowest edge is found by bisection,
// the rest walked up until every mode is counted. Counts as density_of_states
// bins the eigenvalues (a mode within rounding of an edge could fall either
// side); at 2000 grains 0.3 s against 18 s for the dense eigenvalues on this
// 2-core machine. `method` says which ran: a factorisation that fails (a zero
// pivot) or counts that fall along the edges (lost precision) hand over to the
// dense eigenvalues, up to kFullSpectrumGrains (an empty D above).
DensityOfStates density_of_states_by_counting(const State& s, const Box& box, const Hessian& h,
                                              int bins_per_decade = 8, std::string* method = nullptr);

// The crossover frequency omega*, below which D(omega) falls off its plateau
// (Silbert, Liu & Nagel 2005). On the plateau the cumulative fraction of modes
// grows linearly, F(omega) = D_p (omega - omega*): a line fitted to F at the
// bins' upper edges between kOmegaStarWindow times the median frequency,
// extended down to F = 0, gives omega* (exactly, for a D that is 0 below omega*
// and flat above; half of it where a Debye-like tail D ~ omega lies below).
// NaN when it is not resolved: fewer than 20 modes, fewer than 3 edges in the
// window, or an omega* inside the lowest occupied bin (the plateau reaches the
// lowest mode, as at the jamming point of a finite packing).
inline constexpr double kOmegaStarWindow[2] = {0.125, 0.5};
double omega_star(const DensityOfStates& d);

}  // namespace granular
