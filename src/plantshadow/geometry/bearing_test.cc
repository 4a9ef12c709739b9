#include "plantshadow/geometry/bearing.h"

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

Intrinsics Hd(double f) { return Intrinsics::CentredPinhole(f); }

TEST(Bearing, CentredPinholeHasItsPrincipalPointAtTheImageCentre) {
  const Intrinsics k = Intrinsics::CentredPinhole(1234.0, 640, 481);
  EXPECT_EQ(k.fx, 1234.0);
  EXPECT_EQ(k.fy, 1234.0);
  EXPECT_EQ(k.cx, 319.5);
  EXPECT_EQ(k.cy, 240.0);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 481);
  EXPECT_EQ(k.k1, 0.0);
  EXPECT_TRUE(k.Check().ok());
  // The centre pixel looks along the optical axis.
  EXPECT_LT((ViewRayFromPixel(k, {319.5, 240.0}) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
}

TEST(Bearing, Eq3AtKnownAngles) {
  // Straight down is +z of C.
  EXPECT_LT((BearingFromPanTilt({0.3, -kPi / 2}) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
  // Horizon at pan 0 is +x; at pan +90 deg it is +y.
  EXPECT_LT((BearingFromPanTilt({0.0, 0.0}) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((BearingFromPanTilt({kPi / 2, 0.0}) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  // 45 deg below the horizon at pan 0.
  const Eigen::Vector3d u = BearingFromPanTilt({0.0, DegToRad(-45.0)});
  EXPECT_NEAR(u.x(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(u.z(), std::sqrt(0.5), 1e-15);
}

TEST(Bearing, PanTiltRoundTrip) {
  for (double pan_deg = -175; pan_deg < 180; pan_deg += 25) {
    for (double tilt_deg = -89; tilt_deg <= 0; tilt_deg += 11) {
      const PanTilt pt{DegToRad(pan_deg), DegToRad(tilt_deg)};
      const PanTilt back = PanTiltFromBearing(BearingFromPanTilt(pt));
      EXPECT_NEAR(WrapAngle(back.pan - pt.pan), 0.0, 1e-12);
      EXPECT_NEAR(back.tilt, pt.tilt, 1e-12);
    }
  }
}

TEST(Bearing, ViewAxesFollowTheImage) {
  const PanTilt horizon{0.0, 0.0};
  const Eigen::Matrix3d r = CameraFromViewRotation(horizon);
  EXPECT_LT((r.col(2) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);  // optical axis
  EXPECT_LT((r.col(1) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);  // image down is down
  EXPECT_LT((r.col(0) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);  // image right is +pan
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
  for (double tilt_deg = -90; tilt_deg <= 0; tilt_deg += 10) {
    const PanTilt pt{0.7, DegToRad(tilt_deg)};
    EXPECT_LT((CameraFromViewRotation(pt).col(2) - BearingFromPanTilt(pt)).norm(), 1e-15);
  }
}

TEST(Bearing, PixelRightOfCentreHasLargerPan) {
  const Intrinsics k = Hd(1500.0);
  const PanTilt pt{DegToRad(20.0), DegToRad(-30.0)};
  const Eigen::Vector3d centre = BearingFromPixel(pt, k, {k.cx, k.cy});
  EXPECT_LT((centre - BearingFromPanTilt(pt)).norm(), 1e-15);
  const PanTilt right = PanTiltFromBearing(BearingFromPixel(pt, k, {k.cx + 300, k.cy}));
  const PanTilt below = PanTiltFromBearing(BearingFromPixel(pt, k, {k.cx, k.cy + 300}));
  EXPECT_GT(right.pan, pt.pan);
  EXPECT_LT(below.tilt, pt.tilt);  // image down is toward the floor
  EXPECT_NEAR(below.pan, pt.pan, 1e-12);
}

TEST(Bearing, ProjectIsInverseOfRay) {
  Intrinsics k = Hd(2200.0);
  k.k1 = -0.05;
  k.k2 = 0.01;
  for (double u = 0; u < 1920; u += 320) {
    for (double v = 0; v < 1080; v += 270) {
      Eigen::Vector2d px;
      ASSERT_TRUE(ProjectToPixel(k, ViewRayFromPixel(k, {u, v}) * 4.2, &px));
      EXPECT_NEAR(px.x(), u, 1e-9);
      EXPECT_NEAR(px.y(), v, 1e-9);
    }
  }
  Eigen::Vector2d px;
  EXPECT_FALSE(ProjectToPixel(k, {0, 0, -1}, &px));
}

TEST(Intrinsics, CheckRejectsBadValues) {
  EXPECT_TRUE(Hd(1000).Check().ok());
  Intrinsics k = Hd(0.0);
  EXPECT_FALSE(k.Check().ok());
  k = Hd(1000);
  k.cx = std::nan("");
  EXPECT_FALSE(k.Check().ok());
}

}  // namespace
}  // namespace plantshadow
