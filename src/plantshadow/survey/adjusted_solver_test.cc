#include "plantshadow/survey/adjusted_solver.h"

#include <cmath>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/tag_yaw.h"
#include "plantshadow/model/view_geometry.h"
#include "plantshadow/survey/solve.h"
#include "plantshadow/testing/solve_test_util.h"

namespace plantshadow {
namespace {

using solve_test::SceneLandmarks;

TEST(AdjustedSolver, CameraStepIsTheAdjustedResection) {
  const auto s = solve_test::MakeSolveScene();
  const auto landmarks = SceneLandmarks(s);
  const auto step = SolveCameraAdjusted(landmarks);
  const auto direct = SolveAdjustedResection(landmarks);
  ASSERT_TRUE(step.ok() && direct.ok());
  EXPECT_EQ(step->camera.plant_from_camera.translation, direct->plant_from_camera.translation);
  EXPECT_EQ(step->camera.covariance, direct->covariance);
  EXPECT_EQ(step->report, direct->BriefReport());
  ASSERT_EQ(step->residuals.size(), 5u);
  EXPECT_LT((step->camera.plant_from_camera.translation - s.plant_from_camera.translation).norm(), 1e-7);
}

TEST(AdjustedSolver, FlatYawAndItsHomographyFallbackAreExact) {
  const auto s = solve_test::MakeSolveScene();
  const double quad = s.plant.markers.QuadEdge();
  for (size_t k = 0; k < 3; ++k) {
    const PlanarPose marker = s.facility_truth[k] * s.plant.facilities[k].facility_from_marker;
    const TagObservation& t = s.observations.tags[5 + k];
    MarkSighting m = MarkSightingOf(s.observations, t, quad);
    const auto flat = AdjustedMarkerYaw(s.plant_from_camera, m, marker.position.z());
    ASSERT_TRUE(flat.ok());
    EXPECT_LT(std::abs(WrapAngle(*flat - marker.yaw)), 1e-9);
    // A corner ray that points away from the plane: the homography's general yaw.
    m.corner_bearings_in_camera[1] = -m.corner_bearings_in_camera[1];
    const auto fallback = AdjustedMarkerYaw(s.plant_from_camera, m, marker.position.z());
    ASSERT_TRUE(fallback.ok());
    EXPECT_LT(std::abs(WrapAngle(*fallback - marker.yaw)), 1e-6) << k;
    EXPECT_NE(*fallback, *flat);  // it really is the other form
    // Both forms impossible: the corners collinear as well.
    m.corners_px[2] = 0.5 * (m.corners_px[1] + m.corners_px[3]);
    m.corners_px[0] = 0.25 * m.corners_px[1] + 0.75 * m.corners_px[3];
    EXPECT_FALSE(AdjustedMarkerYaw(s.plant_from_camera, m, marker.position.z()).ok());
  }
}

TEST(AdjustedSolver, FacilityStepPropagatesTheCovariance) {
  const auto s = solve_test::MakeSolveScene();
  AdjustedSolver solver;
  ASSERT_TRUE(solver.SolveCamera(SceneLandmarks(s)).ok());
  const auto camera = SolveCameraAdjusted(SceneLandmarks(s));
  const Facility& f = s.plant.facilities[2];
  const MarkSighting m = MarkSightingOf(s.observations, s.observations.tags[7], s.plant.markers.QuadEdge());
  MarkerMounting mounting;
  mounting.facility_from_marker = f.facility_from_marker;
  const auto est = solver.LocateFacility(m, mounting, f.id);
  ASSERT_TRUE(est.ok()) << est.error().ToString();
  EXPECT_LT((est->facility.position - s.facility_truth[2].position).head<2>().norm(), 1e-6);
  EXPECT_LT(std::abs(WrapAngle(est->facility.yaw - s.facility_truth[2].yaw)), 1e-8);
  // The same as geometry/facility_uncertainty.h given the flat yaw.
  const double yaw = *AdjustedMarkerYaw(camera->camera.plant_from_camera, m, f.facility_from_marker.position.z());
  const auto direct = FacilityPoseWithCovariance(camera->camera, ToMarkerSighting(m, f.facility_from_marker.position.z(), yaw), mounting);
  ASSERT_TRUE(direct.ok());
  EXPECT_LT((est->facility.covariance - direct->facility.covariance).norm(), 1e-15);
  // A mark above the camera cannot be cut with its plane in front of it.
  mounting.facility_from_marker.position.z() = 7.0;
  EXPECT_FALSE(solver.LocateFacility(m, mounting, f.id).ok());
}

TEST(AdjustedSolverDeathTest, FacilityBeforeCameraIsABug) {
  const AdjustedSolver solver;
  EXPECT_DEATH((void)solver.LocateFacility(MarkSighting{}, MarkerMounting{}, "F1"), "before a successful SolveCamera");
}

}  // namespace
}  // namespace plantshadow
