#include "plantshadow/core/units.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(Units, DegreesRoundTrip) {
  EXPECT_DOUBLE_EQ(DegToRad(180.0), kPi);
  EXPECT_DOUBLE_EQ(RadToDeg(DegToRad(-37.25)), -37.25);
  EXPECT_NEAR(ArcsecToRad(3600.0), DegToRad(1.0), 1e-15);
}

TEST(Units, WrapAngleIntoHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(DegToRad(370.0)), DegToRad(10.0), 1e-12);
  EXPECT_NEAR(WrapAngle(DegToRad(-190.0)), DegToRad(170.0), 1e-12);
}

}  // namespace
}  // namespace plantshadow
