// The step's vector paths (vector_path.hpp) move every grain as the baseline path
// does, bit for bit: the first half step is the same operations at any width.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "granular/dense_packing.hpp"
#include "granular/presets.hpp"
#include "granular/scene_builder.hpp"
#include "granular/vector_path.hpp"
#include "granular/world.hpp"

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
