// The Hessian (hessian.hpp) against an independent finite difference: forces
// recomputed from positions alone (every pair, its own minimum image, Lees-Edwards
// included), differentiated numerically; and its zero modes counted.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "granular/rattlers.hpp"
#include "hessian.hpp"
#include "mechanics_fixtures.hpp"

namespace {

using namespace granular;

// Spring forces k (R_i + R_j - r) n on every free grain from every overlapping pair
// (free-free and free-wall), no neighbour list; `keep` says which free grains
// take part.
Eigen::VectorXd brute_forces(const State& s, const Box& box, const std::vector<char>& keep, double k_n) {
  const int n = s.size();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(2 * s.n_free);
  for (int i = 0; i < s.n_free; ++i) {
    if (!keep[i]) continue;
    for (int j = 0; j < n; ++j) {
      if (j == i || (j < s.n_free && !keep[j])) continue;
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      if (box.periodic_y) {
        const double k = std::round(dy / box.height);
        dy -= k * box.height;
        dx -= k * (box.lees_edwards ? box.shear_x : 0.0);
      }
      dx -= box.width * std::round(dx / box.width);
      const double r = std::sqrt(dx * dx + dy * dy);
      const double overlap = s.radius[i] + s.radius[j] - r;
      if (overlap <= 0) continue;
      f[2 * i] += k_n * overlap * dx / r;
      f[2 * i + 1] += k_n * overlap * dy / r;
    }
  }
  return f;
}

Hessian hessian_of(const World& w) {
  const std::vector<Contact> contacts = w.contacts();
  return build_hessian(w.state(), contacts, find_rattlers(w.state(), contacts), w.settings().law.k_n);
}

// max |H - (-dF/dx)| over the backbone, relative to max |H|.
double finite_difference_error(const World& w, const Hessian& h) {
  if (h.grains.empty()) return INFINITY;
  std::vector<char> keep(static_cast<std::size_t>(w.state().n_free), 0);
  for (int g : h.grains) keep[g] = 1;
  const Eigen::MatrixXd dense(h.matrix);
  const double eps = 1e-7;
  double worst = 0.0;
  for (std::size_t a = 0; a < h.grains.size(); ++a)
    for (int c = 0; c < 2; ++c) {
      State plus = w.state(), minus = w.state();
      const int g = h.grains[a];
      (c == 0 ? plus.x : plus.y)[g] += eps;
      (c == 0 ? minus.x : minus.y)[g] -= eps;
      const double k = w.settings().law.k_n;
      const Eigen::VectorXd df = (brute_forces(plus, w.box(), keep, k) - brute_forces(minus, w.box(), keep, k)) / (2 * eps);
      for (std::size_t b = 0; b < h.grains.size(); ++b)
        for (int d = 0; d < 2; ++d) {
          const double fd = -df[2 * h.grains[b] + d];
          worst = std::max(worst, std::fabs(dense(2 * b + d, 2 * a + c) - fd));
        }
    }
  return worst / dense.cwiseAbs().maxCoeff();
}
double finite_difference_error(const World& w) { return finite_difference_error(w, hessian_of(w)); }

int zero_modes(const Hessian& h) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(h.matrix), Eigen::EigenvaluesOnly);
  const double scale = es.eigenvalues().cwiseAbs().maxCoeff();
  int zeros = 0;
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) zeros += std::fabs(es.eigenvalues()[k]) < 1e-9 * scale;
  return zeros;
}

TEST(Hessian, MatchesFiniteDifferencesPeriodic) {
  const World w = test::packing_at("periodic", 60, 0.88, 1e-6);
  EXPECT_LT(finite_difference_error(w), 1e-6);
}

TEST(Hessian, MatchesFiniteDifferencesWalled) {
  const World w = test::packing_at("seed", 60, 0.88, 1e-6);
  EXPECT_LT(finite_difference_error(w), 1e-6);
}

TEST(Hessian, MatchesFiniteDifferencesWithAnotherSpringConstant) {
  // k_n = 2.5: the tension term is f / r = k_n delta / r, not delta / r.
  World w = test::packing_at("periodic", 60, 0.88, 1e-3, {"contact.k_n=2.5"});
  w.scale_affine(0.97, 0.97);
  ASSERT_EQ(w.settings().law.k_n, 2.5);
  EXPECT_LT(finite_difference_error(w), 1e-6);
}

TEST(Hessian, MatchesFiniteDifferencesFarFromRestAndSheared) {
  // Far from rest (large overlaps, unbalanced forces) the formula still holds,
  // the tension term included; and through Lees-Edwards images.
  World w = test::packing_at("periodic", 60, 0.88, 1e-3);
  w.scale_affine(0.97, 0.95);
  w.shear_affine(0.05);
  EXPECT_TRUE(w.box().lees_edwards);
  ASSERT_GT(hessian_of(w).grains.size(), 40u);
  EXPECT_LT(finite_difference_error(w), 1e-6);
}

TEST(Hessian, TensionTermIsNeededToMatch) {
  // The same check with K = k n n^T alone fails: the check sees the tension term.
  World w = test::packing_at("periodic", 60, 0.88, 1e-3);
  w.scale_affine(0.97, 0.97);
  Hessian h = hessian_of(w);
  std::vector<Eigen::Triplet<double>> t;
  for (const HessianBond& b : h.bonds) {
    const double nx = b.rx / b.length, ny = b.ry / b.length;
    const double kxx = nx * nx, kxy = nx * ny, kyy = ny * ny;
    auto put = [&](int p, int q, double sign) {
      t.emplace_back(2 * p, 2 * q, sign * kxx), t.emplace_back(2 * p, 2 * q + 1, sign * kxy);
      t.emplace_back(2 * p + 1, 2 * q, sign * kxy), t.emplace_back(2 * p + 1, 2 * q + 1, sign * kyy);
    };
    put(b.a, b.a, 1.0);
    if (b.b >= 0) put(b.b, b.b, 1.0), put(b.a, b.b, -1.0), put(b.b, b.a, -1.0);
  }
  h.matrix.setFromTriplets(t.begin(), t.end());
  EXPECT_GT(finite_difference_error(w, h), 1e-3);
}

TEST(Hessian, ZeroModesAreTheTranslationsInAPeriodicBoxAndNoneWithWalls) {
  {
    const World w = test::packing_at("periodic", 80, 0.88, 1e-8);
    const std::vector<Contact> c = w.contacts();
    const Hessian h = build_hessian(w.state(), c, find_rattlers(w.state(), c), 1.0);
    ASSERT_GT(h.grains.size(), 40u);
    EXPECT_EQ(zero_modes(h), 2);
  }
  {
    const World w = test::packing_at("seed", 80, 0.88, 1e-8);
    const std::vector<Contact> c = w.contacts();
    const Hessian h = build_hessian(w.state(), c, find_rattlers(w.state(), c), 1.0);
    ASSERT_GT(h.grains.size(), 40u);
    EXPECT_EQ(zero_modes(h), 0);
  }
}

TEST(Hessian, RattlersAndTheirBondsAreLeftOut) {
  const World w = test::packing_at("periodic", 80, 0.86, 1e-8);
  const std::vector<Contact> c = w.contacts();
  const Rattlers r = find_rattlers(w.state(), c);
  const Hessian h = build_hessian(w.state(), c, r, 1.0);
  EXPECT_EQ(static_cast<int>(h.grains.size()), w.state().n_free - r.count);
  for (const HessianBond& b : h.bonds) {
    EXPECT_FALSE(r.is_rattler[b.i]);
    if (b.b >= 0) {
      EXPECT_FALSE(r.is_rattler[b.j]);
    }
  }
  EXPECT_EQ(h.matrix.rows(), 2 * static_cast<Eigen::Index>(h.grains.size()));
}

}  // namespace
