// The closed forms themselves, against the example values docs/physics.md quotes, so
// that the collision tests below compare simulations with the right numbers.
#include <gtest/gtest.h>

#include "granular/contact_law.hpp"

using granular::collision_closed_form;

TEST(ClosedForm, MatchesPhysicsMdGammaOne) {
  const auto c = collision_closed_form(1.0, 1.0, 0.5);
  EXPECT_NEAR(c.t_col, 2.37482, 5e-6);
  EXPECT_NEAR(c.restitution, 0.305010, 5e-7);
  EXPECT_NEAR(c.restitution_clamped, 0.400820, 5e-7);
  EXPECT_FALSE(c.overdamped);
}

TEST(ClosedForm, MatchesPhysicsMdGammaOneAndAHalf) {
  const auto c = collision_closed_form(1.0, 1.5, 0.5);
  EXPECT_NEAR(c.restitution, 0.140128, 5e-7);
  EXPECT_NEAR(c.restitution_clamped, 0.281997, 5e-7);
}

TEST(ClosedForm, SmallestSeedPairCollisionTime) {
  // R = 0.2241 grains: m = 0.2, m_ij = 0.1, t_col ~ 1.006 (docs/physics.md).
  const auto c = collision_closed_form(1.0, 1.0, 0.1);
  EXPECT_NEAR(c.t_col, 1.006, 5e-4);
}

TEST(ClosedForm, OverdampedNeverSeparatesWithoutClamp) {
  const auto c = collision_closed_form(1.0, 4.0, 1.0);  // beta = 2 > omega0 = 1
  EXPECT_TRUE(c.overdamped);
  EXPECT_EQ(c.restitution, 0.0);
  EXPECT_GT(c.restitution_clamped, 0.0);
  EXPECT_LT(c.restitution_clamped, 1.0);
}

TEST(ContactLaw, ClampOnlyRemovesAttraction) {
  granular::ContactLaw law{1.0, 1.0, true};
  EXPECT_DOUBLE_EQ(law.normal_force(0.1, 0.0, 0.5), 0.1);
  EXPECT_DOUBLE_EQ(law.normal_force(0.1, 1.0, 0.5), 0.0);  // 0.1 - 0.5 < 0: clamped
  law.non_attractive = false;
  EXPECT_DOUBLE_EQ(law.normal_force(0.1, 1.0, 0.5), 0.1 - 0.5);
}
