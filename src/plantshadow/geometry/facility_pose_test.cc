#include "plantshadow/geometry/facility_pose.h"

#include <random>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/donner_resection.h"
#include "plantshadow/geometry/plane_intersection.h"
#include "plantshadow/geometry/tag_yaw.h"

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

TEST(FacilityPose, PaperPipelineEndToEndNoiseFree) {
  // Resection (Eq. 2-6) -> mark position (Eq. 7-12) -> mark yaw (general form)
  // -> facility pose (Eq. 21), on a synthetic hall; every step must be exact.
  const Rigid3d truth_camera(Eigen::Matrix3d(RotZ(0.4) * RotX(kPi) * RotY(DegToRad(0.2))),
                             Eigen::Vector3d(9.5, 7.2, 7.0));
  const Rigid3d camera_from_plant = Inverse(truth_camera);
  const std::vector<Eigen::Vector3d> landmarks = {
      {0.1, 2.0, 3.1}, {19.9, 3.0, 2.9}, {5.0, 14.9, 3.0}, {15.0, 0.1, 3.2}, {12.0, 14.9, 2.8}};
  std::vector<LandmarkBearing> obs;
  for (size_t i = 0; i < landmarks.size(); ++i) {
    obs.push_back({"L" + std::to_string(i), landmarks[i], (camera_from_plant * landmarks[i]).normalized()});
  }
  const Result<DonnerResection> resection = SolveDonnerResection(obs);
  ASSERT_TRUE(resection.ok()) << resection.error().ToString();
  const Result<BasePlane> base = BasePlaneFromLandmarks(resection->plant_from_camera_sim3, landmarks);
  ASSERT_TRUE(base.ok());

  const Intrinsics k = Intrinsics::CentredPinhole(2200.0);
  const double quad_edge = 0.06;
  for (const PlanarPose& plant_from_facility :
       {PlanarPose{{12.0, 9.0, 0.0}, DegToRad(35.0)}, PlanarPose{{3.0, 11.0, 0.0}, DegToRad(-120.0)}}) {
    const PlanarPose facility_from_marker{{0.3, -0.2, 0.85}, DegToRad(15.0)};
    const PlanarPose plant_from_marker = MarkerPoseFromFacility(plant_from_facility, facility_from_marker);
    // The fine scan centres the tag: aim at its centre.
    const PanTilt pt = PanTiltFromBearing(camera_from_plant * plant_from_marker.position);
    const Rigid3d view_from_marker =
        Inverse(truth_camera * Rigid3d(CameraFromViewRotation(pt), Eigen::Vector3d::Zero())) *
        plant_from_marker.ToRigid();
    std::vector<Eigen::Vector2d> corners;
    std::vector<Eigen::Vector2d> pixels;
    for (const auto& c : ApriltagCornersInTag(quad_edge)) {
      Eigen::Vector2d px;
      ASSERT_TRUE(ProjectToPixel(k, view_from_marker * Eigen::Vector3d(c.x(), c.y(), 0.0), &px));
      corners.push_back(c);
      pixels.push_back(px);
    }
    const Result<MarkPosition> position = IntersectPaper(resection->plant_from_camera_sim3, *base,
                                                         BearingFromPanTilt(pt), plant_from_marker.position.z());
    ASSERT_TRUE(position.ok());
    const Result<MarkerYaw> yaw =
        MarkerYawFromCorners(corners, pixels, k, pt, resection->plant_from_camera.RotationMatrix());
    ASSERT_TRUE(yaw.ok());
    const PlanarPose measured_marker{position->x_in_plant, yaw->yaw};
    ExpectPlanarNear(FacilityPoseFromMarker(measured_marker, facility_from_marker), plant_from_facility, 1e-9);
  }
}

}  // namespace
}  // namespace plantshadow
