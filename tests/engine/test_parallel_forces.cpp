// The force pass split over threads gives the single-thread forces to round-off,
// the same bits on every run for a given thread count, and conserves momentum.
#include <gtest/gtest.h>

#include <random>

#include "granular/dense_packing.hpp"
#include "granular/world.hpp"

namespace {

using namespace granular;

World kicked_world(int threads) {
  DensePacking d = dense_packing(4000);
  std::mt19937_64 gen(7);
  std::normal_distribution<double> kick(0.0, 0.01);
  for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = kick(gen), d.state.vy[i] = kick(gen);
  WorldSettings ws = d.world;
  ws.threads = threads;
  return World(d.state, d.box, ws);
}

TEST(ParallelForces, MatchSingleThreadToRoundOff) {
  World one = kicked_world(1), two = kicked_world(2), three = kicked_world(3);
  for (int k = 0; k < 200; ++k) one.step(), two.step(), three.step();
  const State& a = one.state();
  for (const World* w : {&two, &three}) {
    const State& b = w->state();
    const double scale = a.fx.abs().maxCoeff();
    ASSERT_GT(scale, 0.0);
    EXPECT_LT((a.fx - b.fx).abs().maxCoeff(), 1e-12 * scale);
    EXPECT_LT((a.fy - b.fy).abs().maxCoeff(), 1e-12 * scale);
    EXPECT_LT((a.x - b.x).abs().maxCoeff(), 1e-12);
    EXPECT_NEAR(one.ledger().potential, w->ledger().potential, 1e-12 * std::abs(one.ledger().potential));
  }
}

TEST(ParallelForces, SameBitsOnEveryRunAndMomentumConserved) {
  World a = kicked_world(2), b = kicked_world(2);
  const double px0 = (a.state().mass * a.state().vx).sum();
  for (int k = 0; k < 300; ++k) a.step(), b.step();
  EXPECT_TRUE((a.state().x == b.state().x).all());
  EXPECT_TRUE((a.state().vy == b.state().vy).all());
  EXPECT_NEAR((a.state().mass * a.state().vx).sum(), px0, 1e-12);
  EXPECT_NEAR(a.state().fx.sum(), 0.0, 1e-12);
}

}  // namespace
