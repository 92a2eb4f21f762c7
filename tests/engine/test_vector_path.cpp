// The step's vector paths (vector_path.hpp) move every grain as the baseline path
// does, bit for bit: the first half step is the same operations at any width.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "granular/presets.hpp"
#include "granular/scene_builder.hpp"
#include "granular/world.hpp"
#include "dense_packing.hpp"
#include "forces.hpp"
#include "neighbour_list.hpp"
#include "vector_path.hpp"

namespace {

using namespace granular;

// Restores the path a test found.
struct PathGuard {
  VectorPath saved = active_vector_path();
  ~PathGuard() { set_vector_path(saved); }
};

World kicked(DampingVelocity damping, double speed) {
  DensePacking d = dense_packing(3001);
  std::mt19937_64 gen(5);
  std::normal_distribution<double> kick(0.0, speed);
  for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = kick(gen), d.state.vy[i] = kick(gen);
  WorldSettings ws = d.world;
  ws.damping = damping;
  return World(d.state, d.box, ws);
}

World seed_world() {
  InitialScene scene = build_scene(load_preset("seed"));
  return World(scene.state, scene.box, scene.world);
}

void expect_same_bits(const World& a, const World& b, const std::string& what) {
  const State &s = a.state(), &t = b.state();
  EXPECT_TRUE((s.x == t.x).all()) << what;
  EXPECT_TRUE((s.y == t.y).all()) << what;
  EXPECT_TRUE((s.vx == t.vx).all()) << what;
  EXPECT_TRUE((s.vy == t.vy).all()) << what;
  EXPECT_EQ(a.neighbours().builds(), b.neighbours().builds()) << what;
}

TEST(VectorPath, BaselineIsAlwaysThereAndTheBestIsSupported) {
  EXPECT_TRUE(vector_path_supported(VectorPath::Baseline));
  EXPECT_TRUE(vector_path_supported(best_vector_path()));
  EXPECT_EQ(supported_vector_paths().front(), VectorPath::Baseline);
  EXPECT_STREQ(vector_path_name(VectorPath::Avx512), "avx512");
}

TEST(VectorPath, UnsupportedPathIsRefusedAndNothingChanges) {
  PathGuard guard;
  for (VectorPath p : {VectorPath::Avx2, VectorPath::Avx512}) {
    if (vector_path_supported(p)) continue;
    const VectorPath before = active_vector_path();
    EXPECT_FALSE(set_vector_path(p));
    EXPECT_EQ(active_vector_path(), before);
  }
}

// Fast grains (they cross the periodic seam and trigger rebuilds) on every
// velocity the dashpot may see, a dense periodic packing and a walled scene.
TEST(VectorPath, EveryPathMovesTheBaselinesBits) {
  PathGuard guard;
  const auto paths = supported_vector_paths();
  if (paths.size() < 2) GTEST_SKIP() << "this processor has only the baseline path";
  for (DampingVelocity mode : {DampingVelocity::HalfStep, DampingVelocity::Predicted, DampingVelocity::Corrected}) {
    ASSERT_TRUE(set_vector_path(VectorPath::Baseline));
    World base = kicked(mode, 0.05);
    for (int k = 0; k < 300; ++k) base.step();
    for (VectorPath p : paths) {
      if (p == VectorPath::Baseline) continue;
      ASSERT_TRUE(set_vector_path(p));
      World w = kicked(mode, 0.05);
      for (int k = 0; k < 300; ++k) w.step();
      expect_same_bits(base, w, std::string(vector_path_name(p)) + ", damping mode " +
                                    std::to_string(static_cast<int>(mode)));
    }
  }
  // The seed's walled scene, grains as placed, falling and colliding.
  ASSERT_TRUE(set_vector_path(VectorPath::Baseline));
  World walls = seed_world();
  for (int k = 0; k < 2000; ++k) walls.step();
  for (VectorPath p : paths) {
    if (p == VectorPath::Baseline) continue;
    ASSERT_TRUE(set_vector_path(p));
    World w = seed_world();
    for (int k = 0; k < 2000; ++k) w.step();
    expect_same_bits(walls, w, std::string("seed scene, ") + vector_path_name(p));
  }
}

}  // namespace

namespace {

using namespace granular;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Every force and total of one force pass, bit for bit, on each path against the
// baseline's (a NaN compares by its bits too).
void expect_same_force_bits(State s, const Box& box, const ContactLaw& law, const std::string& what,
                            int threads = 1) {
  PathGuard guard;
  NeighbourList list;
  list.build(s, box, 0.3);
  ForceWorkspace workspace(threads);
  if (threads > 1) {
    ASSERT_GE(list.pair_count(), kParallelPairs) << what << ": too few pairs to split the pass";
  }
  ASSERT_TRUE(set_vector_path(VectorPath::Baseline));
  const ForceTotals base = compute_contact_forces(s, box, list, law, s.vx, s.vy, true, &workspace);
  const Eigen::ArrayXd fx = s.fx, fy = s.fy;
  for (VectorPath p : supported_vector_paths()) {
    if (p == VectorPath::Baseline) continue;
    ASSERT_TRUE(set_vector_path(p));
    for (bool totals : {true, false}) {
      s.fx.setConstant(7.0), s.fy.setConstant(7.0);  // the pass must overwrite every force
      const ForceTotals t = compute_contact_forces(s, box, list, law, s.vx, s.vy, totals, &workspace);
      int differing = 0;
      for (int i = 0; i < s.size(); ++i) differing += bits(s.fx[i]) != bits(fx[i]) || bits(s.fy[i]) != bits(fy[i]);
      EXPECT_EQ(differing, 0) << what << ", " << vector_path_name(p) << (totals ? ", totals" : "");
      if (!totals) continue;
      EXPECT_EQ(bits(t.potential), bits(base.potential)) << what << ", " << vector_path_name(p);
      EXPECT_EQ(bits(t.dissipation), bits(base.dissipation)) << what << ", " << vector_path_name(p);
      EXPECT_EQ(t.contacts, base.contacts) << what << ", " << vector_path_name(p);
    }
  }
}

State kicked_state(int n, double speed, Box& box) {
  DensePacking d = dense_packing(n);
  std::mt19937_64 gen(11);
  std::normal_distribution<double> kick(0.0, speed);
  for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = kick(gen), d.state.vy[i] = kick(gen);
  box = d.box;
  return d.state;
}

// The force pass alone, on every law the kernels are specialised for: no
// dashpot, a dashpot, a dashpot strong enough that the non-attractive clamp
// cuts forces to zero; a periodic packing, the seed's walls, two threads.
TEST(VectorPath, ForcePassGivesTheBaselinesBitsOnEveryLaw) {
  if (supported_vector_paths().size() < 2) GTEST_SKIP() << "this processor has only the baseline path";
  Box box;
  const State dense = kicked_state(6000, 0.3, box);
  const InitialScene seed = build_scene(load_preset("seed"));
  for (double gamma : {0.0, 0.5, 40.0}) {
    for (bool clamp : {false, true}) {
      ContactLaw law;
      law.gamma_n = gamma;
      law.non_attractive = clamp;
      const std::string what = "gamma " + std::to_string(gamma) + (clamp ? ", clamped" : "");
      expect_same_force_bits(dense, box, law, "periodic packing, " + what);
      expect_same_force_bits(dense, box, law, "periodic packing on 2 threads, " + what, 2);
      expect_same_force_bits(seed.state, seed.box, law, "seed walls, " + what);
    }
  }
}

// A grain with more partners than a block of the four-lane kernel holds (a
// radius 40 times the others'), and a NaN position: the same bits as the baseline,
// the NaN passed on to the forces as the baseline passes it, not dropped.
TEST(VectorPath, ForcePassHandlesABigGrainAndANaNAsTheBaseline) {
  if (supported_vector_paths().size() < 2) GTEST_SKIP() << "this processor has only the baseline path";
  State s;
  const int side = 70;
  s.resize(side * side + 1);
  s.n_free = s.size();
  Box box;
  box.periodic_y = true;
  box.width = box.height = side * 0.95;
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05), speed(-0.1, 0.1);
  s.x[0] = s.y[0] = 0.5 * box.width;  // index 0: every partner j > 0 is on its list
  s.radius[0] = 20.0;
  for (int k = 1; k < s.size(); ++k) {
    s.x[k] = ((k - 1) % side + 0.5) * 0.95 + jitter(gen);
    s.y[k] = ((k - 1) / side + 0.5) * 0.95 + jitter(gen);
    s.radius[k] = 0.5;
  }
  for (int k = 0; k < s.size(); ++k) {
    s.mass[k] = s.radius[k] * s.radius[k], s.inv_mass[k] = 1.0 / s.mass[k];
    s.vx[k] = speed(gen), s.vy[k] = speed(gen);
    s.kind[k] = GrainKind::Free;
  }
  NeighbourList list;
  list.build(s, box, 0.3);
  ASSERT_GT(list.start()[1] - list.start()[0], 1000) << "the big grain's partners";
  ContactLaw law;
  law.gamma_n = 0.5;
  expect_same_force_bits(s, box, law, "a big grain among small ones");
  s.x[100] = std::numeric_limits<double>::quiet_NaN();
  expect_same_force_bits(s, box, law, "a NaN position");
  PathGuard guard;
  ASSERT_TRUE(set_vector_path(best_vector_path()));
  compute_contact_forces(s, box, list, law, s.vx, s.vy, true);
  EXPECT_FALSE(std::isfinite(s.fx[100])) << "the NaN grain's force";
}

}  // namespace

namespace {

using granular::ForceKernelChoice;
using granular::ForceKernelKind;

// Drives a choice through whole periods with made-up pass times: it runs the
// kernel its last trial found faster, whichever that is, and asks again each period.
ForceKernelKind settle(ForceKernelChoice& c, double scalar_seconds, double four_lane_seconds) {
  for (long long p = 0; p < ForceKernelChoice::kPeriod; ++p) {
    const ForceKernelKind k = c.next();
    c.record(k, k == ForceKernelKind::Scalar ? scalar_seconds : four_lane_seconds);
  }
  return c.next();
}

TEST(ForceKernelChoice, RunsTheFasterKernelAndTimesBothAgainEachPeriod) {
  ForceKernelChoice c;
  EXPECT_EQ(c.next(), ForceKernelKind::FourLane) << "before any trial";
  EXPECT_EQ(settle(c, 2.0, 1.0), ForceKernelKind::FourLane);
  EXPECT_EQ(settle(c, 1.0, 2.0), ForceKernelKind::Scalar);
  EXPECT_EQ(settle(c, 3.0, 1.5), ForceKernelKind::FourLane);
  // Both kernels are timed in every period's trial.
  int scalar = 0, four = 0;
  for (long long p = 0; p < ForceKernelChoice::kPeriod; ++p) {
    const ForceKernelKind k = c.next();
    (k == ForceKernelKind::Scalar ? scalar : four) += 1;
    c.record(k, 1.0);
  }
  EXPECT_GE(scalar, 3);
  EXPECT_GE(four, 3);
  // One interrupted trial pass does not decide: the fastest of each counts.
  for (long long p = 0; p < ForceKernelChoice::kPeriod; ++p) {
    const ForceKernelKind k = c.next();
    const bool first_four_lane_trial = k == ForceKernelKind::FourLane && p == ForceKernelChoice::kPeriod - 5;
    c.record(k, k == ForceKernelKind::Scalar ? 2.0 : (first_four_lane_trial ? 50.0 : 1.0));
  }
  EXPECT_EQ(c.next(), ForceKernelKind::FourLane);
  // Forced: that kernel on every pass, trials or not; reset() goes back to choosing.
  c.force(ForceKernelKind::Scalar);
  for (long long p = 0; p < 2 * ForceKernelChoice::kPeriod; ++p) {
    ASSERT_EQ(c.next(), ForceKernelKind::Scalar) << "pass " << p;
    c.record(ForceKernelKind::Scalar, 9.0);
  }
  c.reset();
  EXPECT_EQ(settle(c, 2.0, 1.0), ForceKernelKind::FourLane);
}

}  // namespace
