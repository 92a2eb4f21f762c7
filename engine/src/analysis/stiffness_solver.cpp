#include "stiffness_solver.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#if GRANULAR_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace granular {

namespace {

// A pivot at or below this fraction of the largest in magnitude: numerically singular.
constexpr double kSingularPivot = 1e-12;

#if GRANULAR_HAVE_CHOLMOD
// CHOLMOD's LL^T succeeds on a positive-definite matrix however near singular,
// so its pivots are checked as LDL^T's are: cholmod_rcond is the smallest
// diagonal entry of L over the largest, squared for LL^T, that is the ratio of
// LDL^T's smallest pivot to its largest. Eigen keeps the factor protected.
struct CheckedLlt : Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
  double pivot_ratio() { return m_cholmodFactor ? cholmod_rcond(m_cholmodFactor, &cholmod()) : 0.0; }
};
#endif

}  // namespace

struct SymmetricFactor::Impl {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
#if GRANULAR_HAVE_CHOLMOD
  CheckedLlt llt;
#endif
  bool use_llt = false;
};

SymmetricFactor::SymmetricFactor() : impl_(std::make_unique<Impl>()) {}
SymmetricFactor::~SymmetricFactor() = default;
SymmetricFactor::SymmetricFactor(SymmetricFactor&&) noexcept = default;
SymmetricFactor& SymmetricFactor::operator=(SymmetricFactor&&) noexcept = default;

bool cholmod_available() { return GRANULAR_HAVE_CHOLMOD != 0; }

void SymmetricFactor::compute(const Eigen::SparseMatrix<double>& a, ModuliSolver which) {
  rows_ = static_cast<int>(a.rows());
  ok_ = singular_ = false;
  negative_ = 0;
  impl_->use_llt = false;
#if GRANULAR_HAVE_CHOLMOD
  if (which == ModuliSolver::Cholmod) {
    impl_->llt.compute(a);
    if (impl_->llt.info() == Eigen::Success) {
      // Positive definite: no negative mode. A Cholesky factor's diagonal is the
      // square root of LDL^T's pivots.
      impl_->use_llt = true;
      ok_ = true;
      singular_ = !(impl_->llt.pivot_ratio() > kSingularPivot);
      name_ = "CHOLMOD supernodal LL^T";
      return;
    }
  }
#else
  (void)which;
#endif
  name_ = "simplicial LDL^T";
  impl_->ldlt.compute(a);
  if (impl_->ldlt.info() != Eigen::Success) {
    singular_ = true;  // an exactly zero pivot
    return;
  }
  ok_ = true;
  const Eigen::VectorXd d = impl_->ldlt.vectorD();
  const double largest = d.size() ? d.cwiseAbs().maxCoeff() : 0.0;
  for (Eigen::Index k = 0; k < d.size(); ++k) {
    if (d[k] < 0.0) ++negative_;
    if (std::fabs(d[k]) <= kSingularPivot * largest) singular_ = true;
  }
}

Eigen::MatrixXd SymmetricFactor::solve(const Eigen::MatrixXd& b) const {
#if GRANULAR_HAVE_CHOLMOD
  if (impl_->use_llt) return impl_->llt.solve(b);
#endif
  return impl_->ldlt.solve(b);
}

void SymmetricFactor::solve(const double* b, double* x) const {
  const Eigen::Map<const Eigen::VectorXd> bv(b, rows_);
  Eigen::Map<Eigen::VectorXd> xv(x, rows_);
#if GRANULAR_HAVE_CHOLMOD
  if (impl_->use_llt) {
    xv = impl_->llt.solve(bv);
    return;
  }
#endif
  xv = impl_->ldlt.solve(bv);
}

StiffnessSolution solve_stiffness(const Eigen::SparseMatrix<double>& a, const Eigen::MatrixXd& b, ModuliSolver which) {
  SymmetricFactor f;
  f.compute(a, which);
  StiffnessSolution s;
  s.solver = f.name();
  s.singular = f.singular();
  s.negative_pivots = f.negative_pivots();
  s.x = f.ok() ? f.solve(b) : Eigen::MatrixXd::Constant(b.rows(), b.cols(), NAN);
  return s;
}

}  // namespace granular
