#include "granular/spectrum.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <tuple>
#include <utility>

#include "granular/error.hpp"
#include "granular/rattlers.hpp"
#include "hessian.hpp"
#include "stiffness_solver.hpp"
#if GRANULAR_HAVE_LAPACKE
#include <lapacke.h>
// OpenBLAS's, when it is the BLAS linked; weak, so another BLAS links too.
extern "C" void openblas_set_num_threads(int) __attribute__((weak));
#endif

namespace granular {
namespace {

// D = M^-1/2 H M^-1/2 (sparse), one mass per slot.
Eigen::SparseMatrix<double> dynamical_matrix(const State& s, const Hessian& h) {
  Eigen::VectorXd inv_sqrt_m(h.dofs());
  for (std::size_t k = 0; k < h.grains.size(); ++k) {
    const double v = 1.0 / std::sqrt(s.mass[h.grains[k]]);
    inv_sqrt_m[2 * static_cast<Eigen::Index>(k)] = inv_sqrt_m[2 * static_cast<Eigen::Index>(k) + 1] = v;
  }
  return inv_sqrt_m.asDiagonal() * h.matrix * inv_sqrt_m.asDiagonal();
}

// The spectrum's scale, max D_ii (an upper bound on its largest eigenvalue
// over the degree of a grain): what "near 0" and "negative" are measured against,
// so that a scene's masses or k_n do not change which modes count.
double spectrum_scale(const Eigen::SparseMatrix<double>& d) {
  double m = 0.0;
  for (Eigen::Index k = 0; k < d.outerSize(); ++k) m = std::max(m, std::fabs(d.coeff(k, k)));
  return m > 0.0 ? m : 1.0;
}
constexpr double kZeroOfScale = 1e-9;

// Below every eigenvalue of d (Gershgorin): a shift that makes d - sigma I
// positive definite, so shift-invert about it finds the lowest algebraic modes.
double gershgorin_lower(const Eigen::SparseMatrix<double>& d) {
  Eigen::VectorXd off = Eigen::VectorXd::Zero(d.rows());
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(d.rows());
  for (Eigen::Index c = 0; c < d.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d, c); it; ++it)
      (it.row() == it.col() ? diag[it.row()] : off[it.row()]) += it.row() == it.col() ? it.value() : std::fabs(it.value());
  return (diag - off).minCoeff();
}

// (D - sigma I)^-1 x for Spectra's shift-invert mode, factorised once per shift.
class ShiftInvert {
 public:
  using Scalar = double;
  explicit ShiftInvert(const Eigen::SparseMatrix<double>& d) : d_(d) {}
  Eigen::Index rows() const { return d_.rows(); }
  Eigen::Index cols() const { return d_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> identity(d_.rows(), d_.cols());
    identity.setIdentity();
    const Eigen::SparseMatrix<double> shifted = d_ - sigma * identity;
    factor_.compute(shifted);
    if (!factor_.ok())
      throw Error(ErrorKind::Scene, fmt::format("the dynamical matrix shifted by {:.3g} has a zero pivot", sigma));
  }
  void perform_op(const double* x_in, double* y_out) const { factor_.solve(x_in, y_out); }
  long long below_shift() const { return factor_.negative_pivots(); }
  const std::string& solver() const { return factor_.name(); }

 private:
  const Eigen::SparseMatrix<double>& d_;
  SymmetricFactor factor_;
};

// Weight of a unit mode on the uniform translations (mass-weighted).
double translation_weight(const Eigen::Ref<const Eigen::VectorXd>& e, const Eigen::VectorXd& sqrt_m) {
  double tx = 0.0, ty = 0.0;
  const double norm2 = sqrt_m.squaredNorm() / 2.0;  // each of x, y carries half
  for (Eigen::Index k = 0; k < sqrt_m.size(); k += 2) tx += e[k] * sqrt_m[k], ty += e[k + 1] * sqrt_m[k + 1];
  return (tx * tx + ty * ty) / norm2;
}

double participation(const Eigen::Ref<const Eigen::VectorXd>& e) {
  double s2 = 0.0, s4 = 0.0;
  const Eigen::Index n = e.size() / 2;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double a = e[2 * k] * e[2 * k] + e[2 * k + 1] * e[2 * k + 1];
    s2 += a;
    s4 += a * a;
  }
  return s4 > 0.0 ? s2 * s2 / (static_cast<double>(n) * s4) : 0.0;
}

// Fills sp from eigenpairs of D (values ascending, columns unit): the trivial
// modes dropped, participation computed, displacements e / sqrt(m) renormalised.
void keep_modes(const State& s, const Box& box, const Hessian& h, const Eigen::VectorXd& values,
                const Eigen::MatrixXd& vectors, int wanted, bool keep_vectors, Spectrum& sp) {
  Eigen::VectorXd sqrt_m(h.dofs());
  for (std::size_t k = 0; k < h.grains.size(); ++k)
    sqrt_m[2 * static_cast<Eigen::Index>(k)] = sqrt_m[2 * static_cast<Eigen::Index>(k) + 1] = std::sqrt(s.mass[h.grains[k]]);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(values.size()));
  std::iota(order.begin(), order.end(), 0);
  std::vector<char> drop(order.size(), 0);
  if (box.periodic_y) {
    std::vector<double> w(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) w[k] = translation_weight(vectors.col(static_cast<Eigen::Index>(k)), sqrt_m);
    // The two with the most weight on translation, if they are translations
    // (a list of the lowest algebraic modes of an unstable state can lack them).
    for (int t = 0; t < 2 && t < static_cast<int>(order.size()); ++t) {
      std::size_t best = 0;
      double wmax = -1.0;
      for (std::size_t k = 0; k < order.size(); ++k)
        if (!drop[k] && w[k] > wmax) wmax = w[k], best = k;
      if (wmax < 0.5) break;
      drop[best] = 1;
      ++sp.trivial_removed;
    }
  }
  std::vector<Eigen::Index> kept;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (!drop[k]) kept.push_back(static_cast<Eigen::Index>(k));
  if (wanted >= 0 && static_cast<int>(kept.size()) > wanted) kept.resize(static_cast<std::size_t>(wanted));
  if (keep_vectors) sp.displacements.resize(h.dofs(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t c = 0; c < kept.size(); ++c) {
    const Eigen::Index k = kept[c];
    sp.eigenvalues.push_back(values[k]);
    sp.participation.push_back(participation(vectors.col(k)));
    if (keep_vectors) {
      Eigen::VectorXd u = vectors.col(k).cwiseQuotient(sqrt_m);
      sp.displacements.col(static_cast<Eigen::Index>(c)) = u / u.norm();
    }
  }
}

int nontrivial_dofs(const Box& box, const Hessian& h) { return h.dofs() - (box.periodic_y ? 2 : 0); }

}  // namespace

double Spectrum::omega(std::size_t k) const {
  const double v = eigenvalues[k];
  return v >= 0.0 ? std::sqrt(v) : -std::sqrt(-v);
}

Spectrum lowest_modes(const State& s, const Box& box, const Hessian& h, int count, bool vectors) {
  const auto t0 = std::chrono::steady_clock::now();
  const int available = nontrivial_dofs(box, h);
  if (count < 1 || count > available)
    throw Error(ErrorKind::Scene,
                fmt::format("--modes {}: the backbone has {} grains and so {} non-trivial modes{}; ask for 1 to {}",
                            count, h.grains.size(), std::max(available, 0),
                            box.periodic_y ? " (two translations removed)" : "", std::max(available, 0)));
  Spectrum sp;
  sp.grains = h.grains;
  const int trivial = box.periodic_y ? 2 : 0;
  const int nev = count + trivial;
  const int n = h.dofs();
  // Lanczos needs nev < ncv <= n; small problems go to the dense solver.
  if (n <= 400 || nev + 2 >= n) {
    Spectrum all = full_spectrum(s, box, h, vectors, true);
    all.full = false;
    all.eigenvalues.resize(static_cast<std::size_t>(count));
    all.participation.resize(static_cast<std::size_t>(count));
    if (vectors) all.displacements.conservativeResize(Eigen::NoChange, count);
    all.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return all;
  }
  const Eigen::SparseMatrix<double> d = dynamical_matrix(s, h);
  const double scale = spectrum_scale(d);
  ShiftInvert op(d);
  const int ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
  // Just below 0 first: the translations (0) lie nearest, and the factorisation's
  // inertia counts the modes below. With none, the nearest are the lowest; with
  // some, the lowest algebraic modes are found about a shift below them all.
  auto solve = [&](double sigma) {
    Spectra::SymEigsShiftSolver<ShiftInvert> eigs(op, nev, ncv, sigma);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
    if (eigs.info() != Spectra::CompInfo::Successful)
      throw Error(ErrorKind::Relaxation,
                  fmt::format("the lowest {} modes did not converge (Lanczos with {} vectors)", nev, ncv));
    return std::pair<Eigen::VectorXd, Eigen::MatrixXd>(eigs.eigenvalues(), eigs.eigenvectors());
  };
  // Named members, not a structured binding: clang 14 cannot capture those in a lambda.
  std::pair<Eigen::VectorXd, Eigen::MatrixXd> solved = solve(-kZeroOfScale * scale);
  sp.negative_modes = op.below_shift();
  if (sp.negative_modes > 0) solved = solve(gershgorin_lower(d) - kZeroOfScale * scale);
  const Eigen::VectorXd& found = solved.first;
  const Eigen::MatrixXd& found_vecs = solved.second;
  std::vector<Eigen::Index> by_value(static_cast<std::size_t>(found.size()));
  std::iota(by_value.begin(), by_value.end(), 0);
  std::sort(by_value.begin(), by_value.end(), [&](Eigen::Index a, Eigen::Index b) { return found[a] < found[b]; });
  Eigen::VectorXd values(found.size());
  Eigen::MatrixXd vecs(found_vecs.rows(), found_vecs.cols());
  for (std::size_t k = 0; k < by_value.size(); ++k) {
    values[static_cast<Eigen::Index>(k)] = found[by_value[k]];
    vecs.col(static_cast<Eigen::Index>(k)) = found_vecs.col(by_value[k]);
  }
  sp.method = "shift-invert Lanczos (Spectra), " + op.solver();
  keep_modes(s, box, h, values, vecs, count, vectors, sp);
  sp.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sp;
}

Spectrum full_spectrum(const State& s, const Box& box, const Hessian& h, bool vectors, bool participation) {
  const auto t0 = std::chrono::steady_clock::now();
  if (static_cast<int>(h.grains.size()) > kFullSpectrumGrains)
    throw Error(ErrorKind::Scene,
                fmt::format("the whole spectrum of a backbone of {} grains (a dense {} x {} matrix) is over the {} "
                            "grains it is computed for; ask for the lowest modes with --modes K instead",
                            h.grains.size(), h.dofs(), h.dofs(), kFullSpectrumGrains));
  Spectrum sp;
  sp.grains = h.grains;
  sp.full = true;
  sp.method = "dense symmetric eigensolver (Eigen)";
  if (h.dofs() == 0) return sp;
  const bool need_vectors = vectors || participation;
  Eigen::MatrixXd d = Eigen::MatrixXd(dynamical_matrix(s, h));
  Eigen::VectorXd values(d.rows());
#if GRANULAR_HAVE_LAPACKE
  // LAPACK's divide and conquer (dsyevd): a sixth of Eigen's time at 2000 rows.
  sp.method = "dense symmetric eigensolver (LAPACK dsyevd)";
  const int n = static_cast<int>(d.rows());
  if (LAPACKE_dsyevd(LAPACK_COL_MAJOR, need_vectors ? 'V' : 'N', 'L', n, d.data(), n, values.data()) != 0)
    throw Error(ErrorKind::Relaxation, "the dense eigensolver (LAPACK dsyevd) did not converge");
  const Eigen::MatrixXd& modes = d;  // overwritten with the eigenvectors
#else
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d, need_vectors ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  values = es.eigenvalues();
  const Eigen::MatrixXd& modes = need_vectors ? es.eigenvectors() : d;
#endif
  const double zero = kZeroOfScale * std::max(1.0, values.cwiseAbs().maxCoeff());
  for (Eigen::Index k = 0; k < values.size(); ++k) sp.negative_modes += values[k] < -zero;
  if (need_vectors) {
    keep_modes(s, box, h, values, modes, -1, vectors, sp);
  } else {
    // Eigenvalues only (dsyevd 'N': 4.9 s against 10.5 s with vectors at
    // 3900 rows here): the translations are then the two eigenvalues nearest 0. They
    // are 0 to rounding (~1e-13 of the largest); a non-trivial mode of a state
    // the moduli call regular is not (a floppy one would tie with them, and the
    // moduli call that state singular). Where the vectors would remove the same
    // two: tests/engine/test_spectrum.cpp.
    std::vector<char> drop(static_cast<std::size_t>(values.size()), 0);
    for (int t = 0; box.periodic_y && t < 2 && t < values.size(); ++t) {
      Eigen::Index best = -1;
      for (Eigen::Index k = 0; k < values.size(); ++k)
        if (!drop[static_cast<std::size_t>(k)] && (best < 0 || std::fabs(values[k]) < std::fabs(values[best]))) best = k;
      drop[static_cast<std::size_t>(best)] = 1;
      ++sp.trivial_removed;
    }
    for (Eigen::Index k = 0; k < values.size(); ++k)
      if (!drop[static_cast<std::size_t>(k)]) sp.eigenvalues.push_back(values[k]), sp.participation.push_back(NAN);
  }
  sp.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sp;
}

bool set_dense_solver_threads(int threads) {
#if GRANULAR_HAVE_LAPACKE
  if (openblas_set_num_threads == nullptr) return false;
  openblas_set_num_threads(std::max(1, threads));
  return true;
#else
  (void)threads;
  return false;
#endif
}

DensityOfStates density_of_states(const Spectrum& sp, int bins_per_decade) {
  DensityOfStates d;
  std::vector<double> w;
  for (std::size_t k = 0; k < sp.eigenvalues.size(); ++k)
    if (sp.eigenvalues[k] > 0.0) w.push_back(std::sqrt(sp.eigenvalues[k]));
  if (w.empty() || bins_per_decade < 1) return d;
  const auto [lo_it, hi_it] = std::minmax_element(w.begin(), w.end());
  const double step = 1.0 / bins_per_decade;
  const double first = std::floor(std::log10(*lo_it) / step) * step;
  const int bins = std::max(1, static_cast<int>(std::ceil((std::log10(*hi_it) - first) / step + 1e-12)));
  d.count.assign(static_cast<std::size_t>(bins), 0);
  for (int b = 0; b < bins; ++b) {
    d.lower.push_back(std::pow(10.0, first + b * step));
    d.upper.push_back(std::pow(10.0, first + (b + 1) * step));
    d.centre.push_back(std::sqrt(d.lower.back() * d.upper.back()));
  }
  for (double v : w) {
    int b = static_cast<int>(std::floor((std::log10(v) - first) / step));
    b = std::clamp(b, 0, bins - 1);
    ++d.count[static_cast<std::size_t>(b)];
  }
  for (int b = 0; b < bins; ++b)
    d.density.push_back(static_cast<double>(d.count[static_cast<std::size_t>(b)]) /
                        (static_cast<double>(w.size()) * (d.upper[static_cast<std::size_t>(b)] - d.lower[static_cast<std::size_t>(b)])));
  return d;
}

DensityOfStates density_of_states_by_counting(const State& s, const Box& box, const Hessian& h, int bins_per_decade,
                                              std::string* method) {
  DensityOfStates d;
  const int n = h.dofs();
  if (n == 0 || bins_per_decade < 1) return d;
  const auto dense = [&](const char* why) {
    if (method) *method = std::string("dense eigenvalues (") + why + ")";
    if (static_cast<int>(h.grains.size()) > kFullSpectrumGrains) return DensityOfStates{};
    return density_of_states(full_spectrum(s, box, h, false, false), bins_per_decade);
  };
  const Eigen::SparseMatrix<double> dm = dynamical_matrix(s, h);
  Eigen::SparseMatrix<double> identity(n, n);
  identity.setIdentity();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  ldlt.analyzePattern(dm);  // D - sigma I has D's pattern: D's diagonal is full
  bool failed = false;
  int factorisations = 0;
  const auto below = [&](double omega) -> long long {
    ++factorisations;
    ldlt.factorize(dm - omega * omega * identity);
    if (ldlt.info() != Eigen::Success) {
      failed = true;
      return 0;
    }
    const Eigen::VectorXd p = ldlt.vectorD();
    return static_cast<long long>((p.array() < 0.0).count());
  };
  const double step = 1.0 / bins_per_decade;
  const auto edge = [&](int k) { return std::pow(10.0, k * step); };
  // The top: every eigenvalue lies under D's largest absolute row sum (Gershgorin).
  double gershgorin = 0.0;
  for (int c = 0; c < n; ++c) {
    double row = 0.0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(dm, c); it; ++it) row += std::fabs(it.value());
    gershgorin = std::max(gershgorin, row);
  }
  const int k_floor = static_cast<int>(std::floor(-5.0 / step));  // omega = 1e-5
  const int k_top = static_cast<int>(std::ceil(0.5 * std::log10(std::max(gershgorin, 1e-300)) / step)) + 1;
  const long long soft = below(edge(k_floor));  // negative and trivial modes
  if (failed) return dense("a zero pivot");
  if (soft >= n || k_top <= k_floor) {
    if (method) *method = "inertia counts (no mode above omega = 1e-5)";
    return d;
  }
  // The lowest edge with a mode below it.
  int lo = k_floor, hi = k_top;  // below(edge(lo)) == soft < below(edge(hi)) == n
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    (below(edge(mid)) > soft ? hi : lo) = mid;
    if (failed) return dense("a zero pivot");
  }
  // The bins from [lo, hi) up, until all are counted.
  long long last = soft, total = n - soft;
  for (int k = lo; last < n; ++k) {
    if (k >= k_top + 2) return dense("the counts did not reach every mode");
    const long long now = below(edge(k + 1));
    if (failed) return dense("a zero pivot");
    if (now < last) return dense("the counts fell: precision lost");
    d.lower.push_back(edge(k));
    d.upper.push_back(edge(k + 1));
    d.centre.push_back(std::sqrt(d.lower.back() * d.upper.back()));
    d.count.push_back(now - last);
    last = now;
  }
  for (std::size_t b = 0; b < d.count.size(); ++b)
    d.density.push_back(static_cast<double>(d.count[b]) / (static_cast<double>(total) * (d.upper[b] - d.lower[b])));
  if (method) *method = fmt::format("inertia counts ({} sparse LDL^T factorisations)", factorisations);
  return d;
}

double omega_star(const DensityOfStates& d) {
  const std::size_t n = d.count.size();
  long long total = 0;
  for (long long c : d.count) total += c;
  if (n < 4 || total < 20) return NAN;
  // The cumulative fraction F at each bin's upper edge, and the median omega.
  std::vector<double> f(n);
  long long run = 0;
  for (std::size_t b = 0; b < n; ++b) run += d.count[b], f[b] = static_cast<double>(run) / static_cast<double>(total);
  std::size_t m = 0;
  while (m < n && f[m] < 0.5) ++m;
  const double f_below = m == 0 ? 0.0 : f[m - 1];
  const double e_below = d.lower[m];  // the bin's lower edge, where F = f_below
  const double median = std::exp(std::log(e_below) + (0.5 - f_below) / (f[m] - f_below) *
                                                         (std::log(d.upper[m]) - std::log(e_below)));
  // A line F = a + b omega through the edges on the plateau, least squares.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int points = 0;
  for (std::size_t b = 0; b < n; ++b) {
    const double e = d.upper[b];
    if (e < kOmegaStarWindow[0] * median || e > kOmegaStarWindow[1] * median) continue;
    sx += e, sy += f[b], sxx += e * e, sxy += e * f[b];
    ++points;
  }
  if (points < 3) return NAN;
  const double slope = (points * sxy - sx * sy) / (points * sxx - sx * sx);
  const double intercept = (sy - slope * sx) / points;
  if (!(slope > 0.0)) return NAN;
  const double w = -intercept / slope;
  // Not resolved when the plateau reaches down into the lowest occupied bin.
  std::size_t first = 0;
  while (first < n && d.count[first] == 0) ++first;
  return w > d.upper[first] ? w : NAN;
}

Spectrum state_modes(const State& s, const Box& box, const std::vector<Contact>& contacts, double k_n,
                     std::optional<int> count, bool vectors) {
  const Hessian h = build_hessian(s, contacts, find_rattlers(s, contacts), k_n);
  return count ? lowest_modes(s, box, h, *count, vectors) : full_spectrum(s, box, h, vectors);
}

}  // namespace granular
