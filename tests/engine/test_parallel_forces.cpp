// The force pass split over threads gives the single-thread forces to round-off,
// the same bits on every run for a given thread count, and conserves momentum.
#include <gtest/gtest.h>

#include <optional>
#include <random>

#include "granular/dense_packing.hpp"
#include "granular/world.hpp"

namespace {

using namespace granular;

World kicked_world(int threads, int grains = 4000, double speed = 0.01, unsigned seed = 7,
                   std::optional<DampingVelocity> damping = std::nullopt) {
  DensePacking d = dense_packing(grains);
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> kick(0.0, speed);
  for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = kick(gen), d.state.vy[i] = kick(gen);
  WorldSettings ws = d.world;
  ws.threads = threads;
  if (damping) ws.damping = *damping;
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

// The integration's threaded parts (20000 grains: above World::kParallelGrains)
// move every grain as the serial pass does, bit for bit: in a dilute gas each
// grain meets at most one other at a time, so the forces are one pair's on any
// thread count and only the integration could tell one thread from two.
TEST(ParallelIntegration, DiluteGasMovesTheSameBitsOnOneAndTwoThreads) {
  // Each velocity the dashpot may see: the half step, the predicted and the corrected one.
  for (DampingVelocity mode : {DampingVelocity::HalfStep, DampingVelocity::Predicted, DampingVelocity::Corrected}) {
    auto gas = [mode](int threads) {
      World w = kicked_world(threads, 20000, 0.1, 11, mode);
      w.scale_affine(2.2, 2.2);  // nu about 0.18
      return w;
    };
    World one = gas(1), two = gas(2);
    long long touching = 0;
    for (int k = 0; k < 120; ++k) {
      one.step(), two.step();
      if (k % 40 == 0) touching += (one.state().fx != 0.0).count();
    }
    const int m = static_cast<int>(mode);
    EXPECT_GT(touching, 0) << "no collision: the gas tested only the drift (mode " << m << ")";
    EXPECT_TRUE((one.state().x == two.state().x).all()) << "mode " << m;
    EXPECT_TRUE((one.state().y == two.state().y).all()) << "mode " << m;
    EXPECT_TRUE((one.state().vx == two.state().vx).all()) << "mode " << m;
    EXPECT_TRUE((one.state().vy == two.state().vy).all()) << "mode " << m;
    EXPECT_EQ(one.neighbours().builds(), two.neighbours().builds()) << "mode " << m;
  }
}

}  // namespace
