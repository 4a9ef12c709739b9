#include "plantshadow/survey/paper_solver.h"

#include <cmath>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/tag_yaw.h"
#include "plantshadow/model/view_geometry.h"
#include "plantshadow/survey/adjusted_solver.h"
#include "plantshadow/survey/solve.h"
#include "plantshadow/testing/solve_test_util.h"

namespace plantshadow {
namespace {

using solve_test::SceneLandmarks;

TEST(PaperSolver, CameraStepIsDonnerAndTheBasePlane) {
  const auto s = solve_test::MakeSolveScene();
  const auto camera = SolvePaperCamera(SceneLandmarks(s));
  ASSERT_TRUE(camera.ok()) << camera.error().ToString();
  EXPECT_LT((camera->resection.plant_from_camera.translation - s.plant_from_camera.translation).norm(), 1e-6);
  EXPECT_NEAR(camera->resection.plant_from_camera_sim3.scale, 1.0, 1e-7);
  // The floor seen from a camera looking down: n_B along C's +z, 6 m away.
  EXPECT_GT(camera->base.normal_in_camera.z(), 1.0 - 1e-9);
  EXPECT_NEAR(camera->base.normal_in_camera.dot(camera->base.point_in_camera), 6.0, 1e-6);
  // Collinear landmarks do not fix the camera.
  auto line = SceneLandmarks(s);
  for (size_t i = 0; i < line.size(); ++i) line[i].position_in_plant = Eigen::Vector3d(1.0 + 3.0 * static_cast<double>(i), 2.0, 3.0);
  EXPECT_EQ(SolvePaperCamera(line).error().code, ErrorCode::kDegenerate);
}

TEST(PaperSolver, MarkerStepIsEq7To12AndEq18) {
  const auto s = solve_test::MakeSolveScene();
  const auto camera = SolvePaperCamera(SceneLandmarks(s));
  ASSERT_TRUE(camera.ok());
  const Eigen::Matrix3d r_pc = s.plant_from_camera.RotationMatrix();
  for (size_t k = 0; k < 3; ++k) {
    const PlanarPose marker = s.facility_truth[k] * s.plant.facilities[k].facility_from_marker;
    const TagObservation& t = s.observations.tags[5 + k];
    const auto pose =
        PaperMarkerPose(*camera, MarkSightingOf(s.observations, t, s.plant.markers.QuadEdge()), marker.position.z());
    ASSERT_TRUE(pose.ok()) << pose.error().ToString();
    EXPECT_LT((pose->position - marker.position).norm(), 1e-6);
    const Eigen::Matrix3d view_from_marker =
        (r_pc * TrueCameraFromView(s.observations.axis_correction, t.reported)).transpose() * RotZ(marker.yaw);
    EXPECT_LT(std::abs(WrapAngle(pose->yaw - PaperMarkerYawInPlant(r_pc, t.reported, view_from_marker))), 1e-6);
  }
}

TEST(PaperSolver, TakesResidualsAndCovarianceFromTheAdjustedChain) {
  auto s = solve_test::MakeSolveScene();
  PaperSolver paper;
  const auto landmarks = SceneLandmarks(s);
  const auto solution = paper.SolveCamera(landmarks);
  const auto adjusted = SolveCameraAdjusted(landmarks);
  ASSERT_TRUE(solution.ok() && adjusted.ok());
  EXPECT_EQ(solution->camera.covariance, adjusted->camera.covariance);
  EXPECT_EQ(solution->report, adjusted->report);
  EXPECT_EQ(solution->camera.plant_from_camera.translation, SolvePaperCamera(landmarks)->resection.plant_from_camera.translation);
  const Facility& f = s.plant.facilities[1];
  MarkerMounting mounting;
  mounting.facility_from_marker = f.facility_from_marker;
  const auto est = paper.LocateFacility(MarkSightingOf(s.observations, s.observations.tags[6], s.plant.markers.QuadEdge()),
                                        mounting, f.id);
  ASSERT_TRUE(est.ok());
  EXPECT_GT(est->facility.SigmaRadial(), 0.002);
  EXPECT_EQ(paper.method(), SolveMethod::kPaper);
}

}  // namespace
}  // namespace plantshadow
