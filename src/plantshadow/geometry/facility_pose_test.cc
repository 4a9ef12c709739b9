#include "plantshadow/geometry/facility_pose.h"

#include <random>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

void ExpectPlanarNear(const PlanarPose& a, const PlanarPose& b, double tol) {
  EXPECT_LT((a.position - b.position).norm(), tol);
  EXPECT_NEAR(WrapAngle(a.yaw - b.yaw), 0.0, tol);
}

TEST(FacilityPose, WorkedExample) {
  // A table at (4, 3, 0) turned 90 deg; its mark sits 0.5 m along the table's
  // x axis, 0.2 m along its y, on the 0.8 m top, turned 10 deg on the table.
  const PlanarPose plant_from_facility{{4.0, 3.0, 0.0}, DegToRad(90.0)};
  const PlanarPose facility_from_marker{{0.5, 0.2, 0.8}, DegToRad(10.0)};
  const PlanarPose plant_from_marker = MarkerPoseFromFacility(plant_from_facility, facility_from_marker);
  // Table x is plant y: the mark is at (4 - 0.2, 3 + 0.5, 0.8), yaw 100 deg.
  EXPECT_LT((plant_from_marker.position - Eigen::Vector3d(3.8, 3.5, 0.8)).norm(), 1e-12);
  EXPECT_NEAR(plant_from_marker.yaw, DegToRad(100.0), 1e-12);
  ExpectPlanarNear(FacilityPoseFromMarker(plant_from_marker, facility_from_marker), plant_from_facility, 1e-12);
  ExpectPlanarNear(FacilityPoseFromMarkerEq22(plant_from_marker, facility_from_marker), plant_from_facility, 1e-12);
}

TEST(FacilityPose, Eq22AgreesWithPoseAlgebraAndInverts) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const PlanarPose plant_from_marker{{20 * u(rng), 15 * u(rng), 1 + u(rng)}, kPi * u(rng)};
    const PlanarPose facility_from_marker{{2 * u(rng), 2 * u(rng), 1 + 0.5 * u(rng)}, kPi * u(rng)};
    const PlanarPose a = FacilityPoseFromMarker(plant_from_marker, facility_from_marker);
    const PlanarPose b = FacilityPoseFromMarkerEq22(plant_from_marker, facility_from_marker);
    ExpectPlanarNear(a, b, 1e-12);
    ExpectPlanarNear(MarkerPoseFromFacility(a, facility_from_marker), plant_from_marker, 1e-12);
    // The same chain in 3D.
    const Rigid3d r = FacilityPoseFromMarker(plant_from_marker.ToRigid(), facility_from_marker.ToRigid());
    ExpectPlanarNear(PlanarFromRigid(r), a, 1e-12);
    ExpectPlanarNear(PlanarFromRigid(MarkerPoseFromFacility(r, facility_from_marker.ToRigid())), plant_from_marker,
                     1e-12);
  }
}

TEST(FacilityPose, YawWrapsAcrossTheSeam) {
  const PlanarPose plant_from_marker{{1, 1, 1}, DegToRad(-170.0)};
  const PlanarPose facility_from_marker{{0, 0, 1}, DegToRad(30.0)};
  EXPECT_NEAR(FacilityPoseFromMarkerEq22(plant_from_marker, facility_from_marker).yaw, DegToRad(160.0), 1e-12);
  EXPECT_NEAR(FacilityPoseFromMarker(plant_from_marker, facility_from_marker).yaw, DegToRad(160.0), 1e-12);
}

}  // namespace
}  // namespace plantshadow
