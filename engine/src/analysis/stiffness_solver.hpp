// One factorisation of a sparse symmetric stiffness (or shifted dynamical)
// matrix, solved against many right-hand sides: the moduli's non-affine solve and
// the spectrum's shift-invert share it.
//
// Simplicial LDL^T (Eigen, AMD ordering) gives the inertia: D's signs are the
// matrix's eigenvalues' signs (Sylvester), so it counts negative modes and sees a
// zero pivot. It is what Auto uses: CHOLMOD's supernodal LL^T (Debian's
// SuiteSparse, when found), which exists only for a positive-definite matrix,
// was slower at every size bench_moduli measures (up to 10^4 grains), and stays
// selectable (ModuliSolver::Cholmod), falling back to LDL^T when the matrix is
// not positive definite.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <string>

#include "granular/moduli.hpp"

namespace granular {

class SymmetricFactor {
 public:
  SymmetricFactor();
  ~SymmetricFactor();
  SymmetricFactor(SymmetricFactor&&) noexcept;
  SymmetricFactor& operator=(SymmetricFactor&&) noexcept;

  // Factorises a (both triangles stored).
  void compute(const Eigen::SparseMatrix<double>& a, ModuliSolver which = ModuliSolver::Auto);
  bool ok() const { return ok_; }  // false: no factorisation exists (a zero pivot)
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;
  void solve(const double* b, double* x) const;  // one column of rows() entries
  int rows() const { return rows_; }
  long long negative_pivots() const { return negative_; }
  // A pivot at or below 1e-12 of the largest in magnitude: numerically singular.
  bool singular() const { return singular_; }
  const std::string& name() const { return name_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int rows_ = 0;
  bool ok_ = false, singular_ = false;
  long long negative_ = 0;
  std::string name_;
};

struct StiffnessSolution {
  Eigen::MatrixXd x;
  long long negative_pivots = 0;
  bool singular = false;
  std::string solver;
};
StiffnessSolution solve_stiffness(const Eigen::SparseMatrix<double>& a, const Eigen::MatrixXd& b, ModuliSolver which);

}  // namespace granular
