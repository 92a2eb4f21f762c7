// Lees-Edwards images (Box::lees_edwards, World::shear_affine): the sheared
// periodic box the moduli's finite-strain check shears.
// - The neighbour list and the force pass see exactly the pairs and forces a brute
//   force over every pair finds with the sheared minimum image, at strains from
//   1e-9 to past one period.
// - A shear there and back is the packing it started from.
// - Grains that cross the y seam keep their neighbours (y is not wrapped there).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "granular/fire.hpp"
#include "granular/relaxation.hpp"
#include "mechanics_fixtures.hpp"

namespace {

using namespace granular;

struct Brute {
  long long contacts = 0;
  double energy = 0.0;
  Eigen::ArrayXd fx, fy;
};

Brute brute(const World& w) {
  const State& s = w.state();
  const Box& b = w.box();
  Brute out;
  out.fx.setZero(s.n_free);
  out.fy.setZero(s.n_free);
  for (int i = 0; i < s.n_free; ++i)
    for (int j = 0; j < s.n_free; ++j) {
      if (i == j) continue;
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const double k = std::round(dy / b.height);
      dy -= k * b.height;
      dx -= k * b.shear_x;
      dx -= b.width * std::round(dx / b.width);
      const double r = std::hypot(dx, dy), overlap = s.radius[i] + s.radius[j] - r;
      if (overlap <= 0) continue;
      out.fx[i] += overlap * dx / r;
      out.fy[i] += overlap * dy / r;
      if (i < j) ++out.contacts, out.energy += 0.5 * overlap * overlap;
    }
  return out;
}

// Every touching pair, as (i, j) with i < j, by brute force with the sheared image.
std::set<std::pair<int, int>> brute_pairs(const State& s, const Box& b) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < s.n_free; ++i)
    for (int j = i + 1; j < s.n_free; ++j) {
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const double k = std::round(dy / b.height);
      dy -= k * b.height;
      dx -= k * b.shear_x;
      dx -= b.width * std::round(dx / b.width);
      if (dx * dx + dy * dy < std::pow(s.radius[i] + s.radius[j], 2)) out.insert({i, j});
    }
  return out;
}

std::set<std::pair<int, int>> engine_pairs(const World& w) {
  std::set<std::pair<int, int>> out;
  for (const Contact& c : w.contacts()) out.insert({std::min(c.i, c.j), std::max(c.i, c.j)});
  return out;
}

TEST(LeesEdwards, PairsAndForcesEqualBruteForceAtEveryStrain) {
  const World base = test::packing_at("periodic", 150, 0.86, 1e-3, {"contact.gamma_n=0"});
  for (double gamma : {1e-9, 1e-4, 0.01, 0.1, 0.37, 1.3}) {
    World w = base;
    w.shear_affine(gamma);
    SCOPED_TRACE(gamma);
    const Brute b = brute(w);
    EXPECT_EQ(static_cast<long long>(w.contacts().size()), b.contacts);
    EXPECT_NEAR(w.ledger().potential, b.energy, 1e-12 * (1.0 + b.energy));
    const State& s = w.state();
    EXPECT_LT((s.fx.head(s.n_free) - b.fx).abs().maxCoeff(), 1e-12);
    EXPECT_LT((s.fy.head(s.n_free) - b.fy).abs().maxCoeff(), 1e-12);
  }
}

TEST(LeesEdwards, ShearThereAndBackIsTheSamePacking) {
  const World base = test::packing_at("periodic", 150, 0.87, 1e-3, {"contact.gamma_n=0"});
  World w = base;
  w.shear_affine(0.45);
  w.shear_affine(-0.45);
  EXPECT_NEAR(w.box().shear_x, 0.0, 1e-14);
  EXPECT_NEAR(w.ledger().potential, base.ledger().potential, 1e-12);
  EXPECT_EQ(w.contacts().size(), base.contacts().size());
}

TEST(LeesEdwards, DynamicsAcrossTheSeamKeepNeighbours) {
  // A sheared packing run as MD for long enough that grains cross the y seam:
  // the list the engine keeps stays the brute force's at every check.
  World w = test::packing_at("periodic", 150, 0.86, 1e-3, {"contact.gamma_n=0"});
  w.shear_affine(0.2);
  bool crossed = false;
  const double h = w.box().height;
  for (int round = 0; round < 20; ++round) {
    for (int k = 0; k < 50; ++k) w.step();
    ASSERT_EQ(engine_pairs(w), brute_pairs(w.state(), w.box())) << "after " << w.steps() << " steps";
    for (int i = 0; i < w.state().n_free; ++i) crossed = crossed || w.state().y[i] < 0.0 || w.state().y[i] >= h;
  }
  EXPECT_TRUE(crossed) << "no grain crossed the seam: the test did not test it";
}

TEST(LeesEdwards, RandomBoxesAndShearsListEveryPair) {
  // Boxes from one cell a side to ten, offsets from -3 W to +3 W, grains placed
  // anywhere: the sheared list is the brute force's, pair for pair. (A stencil
  // of three columns across the seam instead of five fails it.)
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int boxes = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Box b;
    b.periodic_y = true;
    b.width = 2.2 + u(rng) * 18.0;
    b.height = 2.2 + u(rng) * 10.0;
    // Dense enough that many pairs straddle the seam.
    const int n = 2 + static_cast<int>(u(rng) * 1.2 * b.width * b.height);
    State s;
    s.resize(n);
    s.n_free = n;
    for (int i = 0; i < n; ++i) {
      s.x[i] = u(rng) * b.width, s.y[i] = u(rng) * b.height;
      s.radius[i] = 0.3 + 0.2 * u(rng);
      s.mass[i] = s.inv_mass[i] = 1.0;
    }
    WorldSettings ws;
    World w(s, b, ws);
    w.shear_affine((u(rng) - 0.5) * 6.0 * b.width / b.height);
    EXPECT_EQ(engine_pairs(w), brute_pairs(w.state(), w.box())) << "trial " << trial;
    ++boxes;
  }
  EXPECT_EQ(boxes, 300);
}

}  // namespace
