#include "plantshadow/calibrate/tag_sighting.h"

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

// AxisFromKnownDirection inverts BearingFromPixel: the axis that makes the pixel's
// ray point along d is the axis the pixel was seen at.
TEST(AxisFromKnownDirection, InvertsBearingFromPixel) {
  TagSighting s;
  s.intrinsics = {3000, 3000, 959.5, 539.5, 0, 0, 1920, 1080};
  for (const PanTilt axis : {PanTilt{0.3, -0.4}, PanTilt{-2.9, -1.2}, PanTilt{3.1, -0.1}}) {
    s.reported = {axis.pan + 0.001, axis.tilt - 0.002, 5000};  // the reading is off the truth
    s.detection.centre = Eigen::Vector2d(1200, 300);
    const Eigen::Vector3d d = BearingFromPixel(axis, s.intrinsics, s.detection.centre);
    const PanTilt got = AxisFromKnownDirection(s, d);
    EXPECT_NEAR(std::remainder(got.pan - axis.pan, 2 * kPi), 0.0, 1e-10);
    EXPECT_NEAR(got.tilt, axis.tilt, 1e-10);
  }
}

TEST(ApparentDirection, IsTheBearingOfTheTagCentreAtTheReading) {
  TagSighting s;
  s.intrinsics = {3000, 3000, 959.5, 539.5, 0, 0, 1920, 1080};
  s.reported = {0.5, -0.7, 3000};
  s.detection.centre = Eigen::Vector2d(959.5, 539.5);
  const PanTilt d = ApparentDirection(s);
  EXPECT_NEAR(d.pan, 0.5, 1e-12);
  EXPECT_NEAR(d.tilt, -0.7, 1e-12);
}

}  // namespace
}  // namespace plantshadow
