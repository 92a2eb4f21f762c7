// The force pass split over threads gives the single-thread forces to round-off,
// the same bits on every run for a given thread count, and conserves momentum;
// the rest of the step (neighbour build, integration, sums, FIRE) splits too.
#include <gtest/gtest.h>

#include <optional>
#include <random>

#include "granular/fire.hpp"
#include "granular/world.hpp"
#include "dense_packing.hpp"
#include "forces.hpp"
#include "neighbour_list.hpp"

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
  ASSERT_GE(one.neighbours().pair_count(), kParallelPairs) << "too few pairs to split the pass";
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

// Below kParallelPairs the pass stays on one thread: a small scene's threads
// would only wait for each other (and it gives the 1-thread bits).
TEST(ParallelForces, SmallSceneKeepsOneThreadsBits) {
  World one = kicked_world(1, 400), two = kicked_world(2, 400);
  ASSERT_LT(one.neighbours().pair_count(), kParallelPairs);
  for (int k = 0; k < 200; ++k) one.step(), two.step();
  EXPECT_TRUE((one.state().x == two.state().x).all());
  EXPECT_TRUE((one.state().fx == two.state().fx).all());
  EXPECT_EQ(one.ledger().potential, two.ledger().potential);
}

// The list found by T threads (grain ranges listed apart and put end to end) is
// the serial list, pair for pair, on a walled and a periodic packing.
TEST(ParallelNeighbours, ThreadsListTheSerialPairs) {
  DensePacking d = dense_packing(20000);
  ASSERT_GE(d.state.n_free, NeighbourList::kParallelGrains);
  Box walled = d.box;
  walled.periodic_y = false;
  for (const Box& box : {d.box, walled}) {
    NeighbourList serial;
    serial.build(d.state, box, 0.3);
    for (int threads : {2, 3}) {
      ThreadPool pool(threads);
      NeighbourList split;
      split.build(d.state, box, 0.3, &pool);
      EXPECT_GT(serial.pair_count(), 0u);
      EXPECT_EQ(serial.start(), split.start()) << threads << " threads";
      EXPECT_EQ(serial.partner(), split.partner()) << threads << " threads";
      split.build(d.state, box, 0.3, &pool);  // rebuilt into the same chunks
      EXPECT_EQ(serial.partner(), split.partner()) << threads << " threads, second build";
    }
  }
}

// FIRE's sums and mixing over two threads' grain ranges: the one-thread descent to
// round-off, the same bits on every run, and the kinetic energy the world reports
// is the sum over its grains.
TEST(ParallelFire, TwoThreadsDescendAsOneToRoundOff) {
  auto descend = [](int threads) {
    World w = kicked_world(threads, 20000, 0.01, 5);
    FireRelaxation fire(FireParameters{}, w.settings().dt);
    w.set_dashpot_suspended(true);
    for (int k = 0; k < 60; ++k) fire.step(w), fire.update(w);
    return w;
  };
  World one = descend(1), two = descend(2), again = descend(2);
  ASSERT_GT(two.grain_parts(), 1);
  const State& a = one.state();
  const State& b = two.state();
  const double vscale = a.vx.abs().maxCoeff();
  ASSERT_GT(vscale, 0.0);
  EXPECT_LT((a.x - b.x).abs().maxCoeff(), 1e-12);
  EXPECT_LT((a.vx - b.vx).abs().maxCoeff(), 1e-9 * vscale);
  EXPECT_NEAR(one.kinetic_energy(), two.kinetic_energy(), 1e-9 * one.kinetic_energy());
  EXPECT_NEAR(FireRelaxation::max_force(one), FireRelaxation::max_force(two), 1e-9 * FireRelaxation::max_force(one));
  EXPECT_TRUE((b.x == again.state().x).all());
  EXPECT_TRUE((b.vx == again.state().vx).all());
  EXPECT_EQ(two.kinetic_energy(), again.kinetic_energy());
  const double ke = 0.5 * (b.mass.head(b.n_free) * (b.vx.head(b.n_free).square() + b.vy.head(b.n_free).square())).sum();
  EXPECT_NEAR(two.kinetic_energy(), ke, 1e-12 * ke);
}

}  // namespace
