#include "plantshadow/geometry/flat_marker_yaw.h"

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/tag_yaw.h"

namespace plantshadow {
namespace {

// A ceiling camera 7 m up, tilted 1 deg, and a flat mark anywhere below it.
TEST(FlatMarkerYaw, ExactForOffCentreObliqueMarks) {
  const Rigid3d plant_from_camera(RotZ(0.6) * RotX(kPi - DegToRad(1.0)), Eigen::Vector3d(15, 10, 7));
  const Rigid3d camera_from_plant = Inverse(plant_from_camera);
  const double quad = 0.06;
  const auto corners = ApriltagCornersInTag(quad);
  for (double yaw_deg : {-179.0, -90.0, -33.0, 0.0, 45.0, 120.0, 180.0}) {
    for (const Eigen::Vector3d& at : {Eigen::Vector3d(15.1, 10.2, 0.9), Eigen::Vector3d(2.0, 18.0, 1.1),
                                      Eigen::Vector3d(28.0, 1.5, 0.5)}) {
      std::array<Eigen::Vector3d, 4> bearings;
      for (size_t i = 0; i < 4; ++i) {
        const Eigen::Vector3d p = at + RotZ(DegToRad(yaw_deg)) * Eigen::Vector3d(corners[i].x(), corners[i].y(), 0);
        bearings[i] = (camera_from_plant * p).normalized();
      }
      auto yaw = FlatMarkerYaw(bearings, plant_from_camera, at.z(), quad);
      ASSERT_TRUE(yaw.ok()) << yaw.error().ToString();
      EXPECT_NEAR(WrapAngle(*yaw - DegToRad(yaw_deg)), 0.0, 1e-9) << yaw_deg;
    }
  }
}

TEST(FlatMarkerYaw, RayAboveThePlaneIsAnError) {
  const Rigid3d plant_from_camera(RotX(kPi), Eigen::Vector3d(0, 0, 7));
  std::array<Eigen::Vector3d, 4> bearings;
  bearings.fill(Eigen::Vector3d(1, 0, 0));  // horizontal: never reaches z = 1
  auto yaw = FlatMarkerYaw(bearings, plant_from_camera, 1.0, 0.06);
  ASSERT_FALSE(yaw.ok());
  EXPECT_NE(yaw.error().message.find("corner 0"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow
