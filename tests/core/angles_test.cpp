#include "nav/core/angles.hpp"

#include <gtest/gtest.h>

namespace nav {

TEST(Angles, GivenAnyDegreesWhenWrappedTo360ThenInHalfOpenRange) {
  EXPECT_DOUBLE_EQ(wrap360Deg(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap360Deg(360.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap360Deg(-90.0), 270.0);
  EXPECT_DOUBLE_EQ(wrap360Deg(725.0), 5.0);
  EXPECT_DOUBLE_EQ(wrap360Deg(-1e-17), 0.0);
  EXPECT_LT(wrap360Deg(-1e-12), 360.0);
}

TEST(Angles, GivenAnyDegreesWhenWrappedTo180ThenMinus180Excluded) {
  EXPECT_DOUBLE_EQ(wrap180Deg(180.0), 180.0);
  EXPECT_DOUBLE_EQ(wrap180Deg(-180.0), 180.0);
  EXPECT_DOUBLE_EQ(wrap180Deg(190.0), -170.0);
  EXPECT_DOUBLE_EQ(wrap180Deg(-350.0), 10.0);
}

TEST(Angles, GivenRadiansWhenWrappedThenSameRulesAsDegrees) {
  EXPECT_NEAR(wrapPi(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapPi(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapTwoPi(-kPi / 2.0), 1.5 * kPi, 1e-12);
  EXPECT_NEAR(radToDeg(degToRad(123.4)), 123.4, 1e-12);
  EXPECT_NEAR(degToRad(180.0), kPi, 1e-15);
}

}  // namespace nav
