#include "plantshadow/geometry/plane_intersection.h"

#include <random>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

const std::vector<Eigen::Vector3d> kLandmarks = {
    {0.1, 2.0, 3.1}, {19.9, 3.0, 2.9}, {5.0, 14.9, 3.0}, {15.0, 0.1, 3.2}, {12.0, 14.9, 2.8}};

Eigen::Vector3d BearingTo(const Sim3d& plant_from_camera, const Eigen::Vector3d& x_in_plant) {
  return (Inverse(plant_from_camera) * x_in_plant).normalized();
}

TEST(PlaneIntersection, BothFormsRecoverTheMarkAndAgree) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> xy(0.5, 19.5);
  std::uniform_real_distribution<double> z(0.0, 2.0);
  for (double scale : {1.0, 1.004, 0.997}) {
    for (double yaw_deg : {0.0, 63.0, -150.0}) {
      // A ceiling camera, slightly out of level (0.3 deg), 7 m up.
      const Sim3d plant_from_camera(
          scale, Eigen::Matrix3d(RotZ(DegToRad(yaw_deg)) * RotX(kPi) * RotY(DegToRad(0.3))),
          Eigen::Vector3d(9.5, 7.2, 7.0));
      const Result<BasePlane> base = BasePlaneFromLandmarks(plant_from_camera, kLandmarks);
      ASSERT_TRUE(base.ok()) << base.error().ToString();
      // The floor normal points away from the camera, i.e. down in the plant.
      EXPECT_LT((plant_from_camera.rotation * base->normal_in_camera - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
      for (int k = 0; k < 20; ++k) {
        const Eigen::Vector3d mark(xy(rng), 0.75 * xy(rng), z(rng));
        const Eigen::Vector3d a = BearingTo(plant_from_camera, mark);
        const Result<MarkPosition> paper = IntersectPaper(plant_from_camera, *base, a, mark.z());
        const Result<MarkPosition> direct = IntersectHorizontalPlane(plant_from_camera, a, mark.z());
        ASSERT_TRUE(paper.ok() && direct.ok());
        EXPECT_LT((paper->x_in_plant - mark).norm(), 1e-9);
        EXPECT_LT((direct->x_in_plant - mark).norm(), 1e-9);
        EXPECT_LT((paper->x_in_plant - direct->x_in_plant).norm(), 1e-10);
        EXPECT_LT((paper->x_in_camera - direct->x_in_camera).norm(), 1e-10);
        EXPECT_NEAR(paper->ray_length, direct->ray_length, 1e-10);
        EXPECT_NEAR(direct->ray_length, (Inverse(plant_from_camera) * mark).norm(), 1e-9);
      }
    }
  }
}

TEST(PlaneIntersection, OffPlaneBearingLandsOnThePlane) {
  // Any bearing: both forms put the point on z = h, along the ray.
  const Sim3d plant_from_camera(1.002, Eigen::Matrix3d(RotX(kPi) * RotX(DegToRad(2.0))), Eigen::Vector3d(3, 4, 6.5));
  const Result<BasePlane> base = BasePlaneFromLandmarks(plant_from_camera, kLandmarks);
  ASSERT_TRUE(base.ok());
  const Eigen::Vector3d a = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const auto paper = IntersectPaper(plant_from_camera, *base, a, 0.85);
  const auto direct = IntersectHorizontalPlane(plant_from_camera, a, 0.85);
  ASSERT_TRUE(paper.ok() && direct.ok());
  EXPECT_NEAR(paper->x_in_plant.z(), 0.85, 1e-12);
  EXPECT_NEAR(direct->x_in_plant.z(), 0.85, 1e-12);
  EXPECT_LT(paper->x_in_camera.normalized().cross(a).norm(), 1e-12);
}

TEST(PlaneIntersection, ParallelAndAwayRaysAreErrors) {
  const Sim3d plant_from_camera(1.0, Eigen::Matrix3d(RotX(kPi)), Eigen::Vector3d(9.5, 7.2, 7.0));
  const Result<BasePlane> base = BasePlaneFromLandmarks(plant_from_camera, kLandmarks);
  ASSERT_TRUE(base.ok());
  const Eigen::Vector3d horizontal(1.0, 0.0, 0.0);  // C x = plant x: a horizontal ray
  auto r = IntersectHorizontalPlane(plant_from_camera, horizontal, 0.5, "mark 'M7'");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(r.error().message.find("parallel"), std::string::npos);
  EXPECT_NE(r.error().message.find("'M7'"), std::string::npos);
  EXPECT_FALSE(IntersectPaper(plant_from_camera, *base, horizontal, 0.5).ok());

  const Eigen::Vector3d up(0.1, 0.0, -1.0);  // C -z is plant +z: toward the ceiling
  r = IntersectHorizontalPlane(plant_from_camera, up, 0.5);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("away"), std::string::npos);
  r = IntersectPaper(plant_from_camera, *base, up, 0.5);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("away"), std::string::npos);
  // A mark above the camera is behind it for a downward ray.
  EXPECT_FALSE(IntersectHorizontalPlane(plant_from_camera, Eigen::Vector3d(0, 0, 1), 8.0).ok());
  EXPECT_FALSE(IntersectPaper(plant_from_camera, *base, Eigen::Vector3d(0, 0, 1), 8.0).ok());

  EXPECT_EQ(IntersectHorizontalPlane(plant_from_camera, Eigen::Vector3d(0, 0, std::nan("")), 0.5).error().code,
            ErrorCode::kInvalidArgument);
}

TEST(PlaneIntersection, BasePlaneNeedsLandmarksSpanningThePlan) {
  const Sim3d plant_from_camera(1.0, Eigen::Matrix3d(RotX(kPi)), Eigen::Vector3d(9.5, 7.2, 7.0));
  // Three landmarks on one wall at different heights: collinear in plan.
  const std::vector<Eigen::Vector3d> wall = {{0.1, 2.0, 3.1}, {0.1, 6.0, 2.0}, {0.1, 12.0, 3.5}};
  const auto r = BasePlaneFromLandmarks(plant_from_camera, wall);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kDegenerate);
  EXPECT_FALSE(BasePlaneFromLandmarks(plant_from_camera, {{1, 2, 3}, {4, 5, 6}}).ok());
}

}  // namespace
}  // namespace plantshadow
