// The one factorisation behind the moduli and the spectrum (stiffness_solver.hpp):
// both solvers call the same matrices singular, and solve the same systems alike.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <vector>

#include "granular/moduli.hpp"
#include "stiffness_solver.hpp"

namespace granular {
namespace {

Eigen::SparseMatrix<double> diagonal(const std::vector<double>& d) {
  Eigen::SparseMatrix<double> a(static_cast<Eigen::Index>(d.size()), static_cast<Eigen::Index>(d.size()));
  for (std::size_t k = 0; k < d.size(); ++k) a.insert(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)) = d[k];
  a.makeCompressed();
  return a;
}

// A chain of unit springs hung from a wall at one end, free at the other, one
// spring `soft`: what hangs below it is held by that spring alone, so the
// smallest eigenvalue (and pivot) is of order `soft`.
Eigen::SparseMatrix<double> chain(int n, int soft_at, double soft) {
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < n; ++k) {  // spring k joins dof k-1 (the wall for k = 0) and dof k
    const double s = k == soft_at ? soft : 1.0;
    t.emplace_back(k, k, s);
    if (k > 0) t.emplace_back(k - 1, k - 1, s), t.emplace_back(k - 1, k, -s), t.emplace_back(k, k - 1, -s);
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

std::vector<ModuliSolver> solvers() {
  std::vector<ModuliSolver> s{ModuliSolver::Simplicial};
  if (cholmod_available()) s.push_back(ModuliSolver::Cholmod);
  return s;
}

TEST(StiffnessSolver, ANearlySingularPositiveMatrixIsSingularForEverySolver) {
  // CHOLMOD's LL^T succeeded on these and called them regular, so the moduli
  // of a state with a near-floppy mode came out finite and wrong.
  for (ModuliSolver which : solvers()) {
    SCOPED_TRACE(static_cast<int>(which));
    SymmetricFactor f;
    f.compute(diagonal({1.0, 2.0, 1e-13}), which);
    EXPECT_TRUE(f.singular()) << f.name();
    f.compute(diagonal({1.0, 2.0, 1e-11}), which);
    EXPECT_FALSE(f.singular()) << f.name();
    // The pivot ratio, not the smallest pivot: scaled by 1e-6, still regular.
    f.compute(diagonal({1e-6, 2e-6, 1e-17}), which);
    EXPECT_FALSE(f.singular()) << f.name();
    EXPECT_EQ(f.negative_pivots(), 0);
  }
}

TEST(StiffnessSolver, BothSolversAgreeOnAChainWithASoftSpring) {
  for (double soft : {1e-3, 1e-9, 1e-14}) {
    const Eigen::SparseMatrix<double> a = chain(40, 17, soft);
    const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(40, 2);
    std::vector<StiffnessSolution> out;
    for (ModuliSolver which : solvers()) out.push_back(solve_stiffness(a, b, which));
    for (const StiffnessSolution& s : out) {
      SCOPED_TRACE(s.solver);
      EXPECT_EQ(s.singular, soft < 1e-12) << "soft spring " << soft;
      EXPECT_EQ(s.negative_pivots, 0);
      if (!s.singular) {
        EXPECT_LT((a * s.x - b).norm(), 1e-6 * b.norm()) << "soft spring " << soft;
      }
    }
    if (out.size() == 2 && !out[0].singular) {
      EXPECT_LT((out[0].x - out[1].x).norm(), 1e-6 * out[0].x.norm()) << "soft spring " << soft;
    }
  }
}

}  // namespace
}  // namespace granular
