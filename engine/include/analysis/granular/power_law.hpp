// Power laws y = A x^e fitted on log-log axes, and their errors by bootstrap:
// the exponents of the jamming transition, Z_rf - Z_c ~ (nu - nu_J)^beta and
// P ~ (nu - nu_J)^psi (O'Hern et al., PRE 68, 011306, 2003), over an ensemble.
//
// Design note. Least squares on (ln x, ln y), every point weighted alike: the
// points are a log-spaced series of distances above nu_J, so each decade counts
// once. Points with x <= 0 or y <= 0 (not above nu_J, or no excess contacts yet)
// have no logarithm and are left out, and counted. The error of an ensemble's
// exponent is the standard deviation of the exponents fitted to resamples of
// its members (seeds) with replacement: the members are what is random here,
// not the points of one member, which are correlated (one packing compressed
// on). The resampling draws from a generator seeded by the caller, so a report
// is the same every time it is made.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace granular {

struct PowerFit {
  bool ok = false;
  double exponent = NAN, prefactor = NAN;
  double exponent_stderr = NAN;  // of the slope, from the residuals (NaN with 2 points)
  int points = 0, left_out = 0;  // used, and dropped for x <= 0 or y <= 0 (or not finite)
  std::string reason;            // why not ok, a clause ("" when ok)
};

// y = prefactor x^exponent over the points with x > 0 and y > 0; at least two
// distinct x are needed.
PowerFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y);

// One member's points (x, y), for the pooled fit and its bootstrap.
struct PowerSeries {
  std::vector<double> x, y;
};

struct PooledFit {
  PowerFit fit;                 // all members' points together
  double exponent_err = NAN;    // sd of the exponent over bootstrap resamples of the members
  int resamples = 0;            // that fitted (a resample may hold too few points)
};

// The pooled fit and its bootstrap error over `resamples` resamples of the
// members, drawn with the generator seeded by `rng_seed`.
PooledFit fit_pooled(const std::vector<PowerSeries>& members, int resamples = 1000, std::uint64_t rng_seed = 1);

// The fit of the members' means: at each x of the first member's series (the
// members share it), the mean of the members' finite y there; a mean <= 0 is
// left out (PowerFit::left_out). For a quantity a single member may have <= 0
// (a shear modulus near nu_J), which a pooled fit would drop and so bias. The
// error as fit_pooled's: the members resampled with replacement.
PooledFit fit_means(const std::vector<PowerSeries>& members, int resamples = 1000, std::uint64_t rng_seed = 1);
// The means fit_means fits (NaN at an x where no member has a finite y).
PowerSeries member_means(const std::vector<PowerSeries>& members);

// Any fit of `members` members, given the members it is made of (with
// repeats), and its bootstrap error as fit_pooled's.
PooledFit fit_bootstrapped(std::size_t members, const std::function<PowerFit(const std::vector<std::size_t>&)>& fit,
                           int resamples = 1000, std::uint64_t rng_seed = 1);

}  // namespace granular
