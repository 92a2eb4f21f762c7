// build_scene: what it refuses before it allocates.
#include <gtest/gtest.h>

#include <string>

#include "granular/scene_builder.hpp"

using namespace granular;

TEST(SceneBuilder, GrainsThatWouldNotFitInMemoryAreRefusedByKeyWithTheNumbers) {
  const std::uint64_t gib = 1ull << 30;
  EXPECT_EQ(memory_problem(1'000'000, 2 * gib), "");  // 0.47 GiB
  const std::string why = memory_problem(10'000'000, 2 * gib);
  EXPECT_NE(why.find("grains.count = 10000000: needs about 4.66 GiB"), std::string::npos) << why;
  EXPECT_NE(why.find("2.00 GiB available"), std::string::npos) << why;
  EXPECT_NE(why.find("lower grains.count to at most 4294967"), std::string::npos) << why;
  EXPECT_GT(available_memory(), 0u);
}
