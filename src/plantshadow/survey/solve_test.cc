#include "plantshadow/survey/solve.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/tag_yaw.h"
#include "plantshadow/model/view_geometry.h"
#include "plantshadow/survey/paper_solver.h"
#include "plantshadow/testing/solve_test_util.h"

namespace plantshadow {
namespace {

using solve_test::MakeSolveScene;
using solve_test::SolveScene;

double CameraPositionError(const Shadow& shadow, const SolveScene& s) {
  return (shadow.plant_from_camera.translation - s.plant_from_camera.translation).norm();
}
double CameraRotationError(const Shadow& shadow, const SolveScene& s) {
  return shadow.plant_from_camera.rotation.angularDistance(s.plant_from_camera.rotation);
}

bool HasMessage(const Solution& solution, const std::string& text) {
  return std::find(solution.messages.begin(), solution.messages.end(), text) != solution.messages.end();
}

TEST(SolveShadow, AdjustedRecoversTheTruthFromNoiseFreeObservations) {
  const SolveScene s = MakeSolveScene();
  const auto solved = SolveShadow(s.plant, s.observations);
  ASSERT_TRUE(solved.ok()) << solved.error().ToString();
  const Shadow& shadow = solved->shadow;
  EXPECT_EQ(shadow.method, "adjusted");
  EXPECT_EQ(shadow.plant_name, s.plant.name);
  EXPECT_EQ(shadow.strategy, "fast");
  EXPECT_DOUBLE_EQ(shadow.camera_seconds, 10.0);
  EXPECT_LT(CameraPositionError(shadow, s), 1e-7);
  EXPECT_LT(CameraRotationError(shadow, s), 1e-8);
  // A camera σ from 5 landmarks at 5 mm survey σ: millimetres, not zero, not metres.
  for (int a = 3; a < 6; ++a) {
    EXPECT_GT(std::sqrt(shadow.camera_covariance(a, a)), 2e-4);
    EXPECT_LT(std::sqrt(shadow.camera_covariance(a, a)), 0.02);
  }
  ASSERT_EQ(shadow.facilities.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const FacilityResult& f = shadow.facilities[k];
    ASSERT_TRUE(f.found) << f.id;
    EXPECT_EQ(f.id, s.plant.facilities[k].id);
    EXPECT_EQ(f.observations, 1);
    EXPECT_LT((f.plant_from_facility.position.head<2>() - s.facility_truth[k].position.head<2>()).norm(), 1e-6) << f.id;
    EXPECT_LT(std::abs(WrapAngle(f.plant_from_facility.yaw - s.facility_truth[k].yaw)), 1e-6) << f.id;
    const PlanarPose marker = s.facility_truth[k] * s.plant.facilities[k].facility_from_marker;
    EXPECT_LT((f.plant_from_marker.position - marker.position).norm(), 1e-6) << f.id;
    // σ_xy at least the mounting σ (2 mm per axis); below 1.5 cm with the height's σ in it (the
    // plan's DIN row 3 floor, 7.5 mm, against ranges from 0.2 px corners on quads of about 60 px).
    EXPECT_GT(f.SigmaXy(), 0.002 * std::sqrt(2.0)) << f.id;
    EXPECT_LT(f.SigmaXy(), 0.015) << f.id;
    EXPECT_GT(f.SigmaYaw(), DegToRad(0.2) * 0.99) << f.id;
  }
  ASSERT_EQ(shadow.landmarks.size(), 5u);
  for (const LandmarkResult& l : shadow.landmarks) {
    EXPECT_TRUE(l.found);
    EXPECT_FALSE(l.rejected);
    EXPECT_LT(l.residual, 1e-9);
    EXPECT_EQ(l.message, "");
  }
  EXPECT_TRUE(solved->messages.empty());
  EXPECT_NE(solved->resection_report.find("adjusted resection: 5 landmarks, 0 rejected"), std::string::npos);
}

TEST(SolveShadow, PaperMethodRunsThePaperChain) {
  const SolveScene s = MakeSolveScene();
  SolveOptions options;
  options.method = SolveMethod::kPaper;
  const auto paper = SolveShadow(s.plant, s.observations, options);
  ASSERT_TRUE(paper.ok()) << paper.error().ToString();
  const Shadow& shadow = paper->shadow;
  EXPECT_EQ(shadow.method, "paper");
  EXPECT_LT(CameraPositionError(shadow, s), 1e-6);  // Donner + Helmert are exact on exact data
  EXPECT_LT(CameraRotationError(shadow, s), 1e-7);
  const Eigen::Matrix3d r_pc = s.plant_from_camera.RotationMatrix();
  for (size_t k = 0; k < 3; ++k) {
    const FacilityResult& f = shadow.facilities[k];
    ASSERT_TRUE(f.found);
    const PlanarPose marker = s.facility_truth[k] * s.plant.facilities[k].facility_from_marker;
    // Eq. 7-12 put the mark where it is ...
    EXPECT_LT((f.plant_from_marker.position.head<2>() - marker.position.head<2>()).norm(), 1e-6) << f.id;
    // ... Eq. 18-19 give the yaw that they give at the true geometry (exact only face-on) ...
    const TagObservation& t = s.observations.tags[s.plant.landmarks.size() + k];
    const Eigen::Matrix3d view_from_marker =
        (r_pc * TrueCameraFromView(s.observations.axis_correction, t.reported)).transpose() * RotZ(marker.yaw);
    const double eq18 = PaperMarkerYawInPlant(r_pc, t.reported, view_from_marker);
    EXPECT_LT(std::abs(WrapAngle(f.plant_from_marker.yaw - eq18)), 1e-6) << f.id;
    // ... and Eq. 22 turns the mounting offset with that yaw.
    const PlanarPose expected = PlanarPose{marker.position, eq18} * Inverse(s.plant.facilities[k].facility_from_marker);
    EXPECT_LT((f.plant_from_facility.position.head<2>() - expected.position.head<2>()).norm(), 1e-6) << f.id;
    EXPECT_GT(f.SigmaXy(), 0.0);
  }
  // F1 is seen face-on with a plumb pan axis: there Eq. 18 is exact. F2 and F3
  // are not, and the paper's yaw is measurably off (the adjusted one is not).
  EXPECT_LT(std::abs(WrapAngle(shadow.facilities[0].plant_from_facility.yaw - s.facility_truth[0].yaw)), 1e-6);
  for (size_t k : {1u, 2u})
    EXPECT_GT(std::abs(WrapAngle(shadow.facilities[k].plant_from_facility.yaw - s.facility_truth[k].yaw)),
              DegToRad(0.05))
        << shadow.facilities[k].id;
}

TEST(SolveShadow, BumpedLandmarkIsRejectedWithItsReason) {
  SolveScene s = MakeSolveScene();
  // L3 was bumped 0.3 m after the survey: seen at its new place, surveyed at the old.
  s.landmark_truth[2] += Eigen::Vector3d(0.3, 0.0, 0.0);
  s.observations.tags[2] = solve_test::RenderTag(s.plant_from_camera, 102, s.landmark_truth[2],
                                                 solve_test::FaceUpCorners(s.landmark_truth[2], 0.0, s.plant.markers.QuadEdge()),
                                                 s.landmark_truth[2]);
  const auto solved = SolveShadow(s.plant, s.observations);
  ASSERT_TRUE(solved.ok()) << solved.error().ToString();
  const Shadow& shadow = solved->shadow;
  EXPECT_LT(CameraPositionError(shadow, s), 1e-6);  // the other four are exact
  ASSERT_EQ(shadow.landmarks.size(), 5u);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(shadow.landmarks[i].rejected, i == 2) << shadow.landmarks[i].id;
  const LandmarkResult& l3 = shadow.landmarks[2];
  EXPECT_EQ(l3.id, "L3");
  EXPECT_GT(l3.normalized_residual, 20.0);
  EXPECT_GT(l3.residual, DegToRad(1.0));  // 0.3 m at about 8.7 m
  EXPECT_EQ(l3.message.rfind("landmark L3 (tag 102) rejected: residual ", 0), 0u) << l3.message;
  EXPECT_NE(l3.message.find(" sigma (chi-square test at 0.1 %); it may have been bumped or misread"), std::string::npos);
  EXPECT_TRUE(HasMessage(*solved, l3.message));
  for (size_t i : {0u, 1u, 3u, 4u}) EXPECT_EQ(shadow.landmarks[i].message, "");
  for (size_t k = 0; k < 3; ++k)
    EXPECT_LT((shadow.facilities[k].plant_from_facility.position - s.facility_truth[k].position).head<2>().norm(), 1e-5);
}

TEST(SolveShadow, PaperMethodDropsTheLandmarkItReportsAsRejected) {
  SolveScene s = MakeSolveScene();
  s.landmark_truth[2] += Eigen::Vector3d(0.3, 0.0, 0.0);
  s.observations.tags[2] = solve_test::RenderTag(s.plant_from_camera, 102, s.landmark_truth[2],
                                                 solve_test::FaceUpCorners(s.landmark_truth[2], 0.0, s.plant.markers.QuadEdge()),
                                                 s.landmark_truth[2]);
  SolveOptions options;
  options.method = SolveMethod::kPaper;
  const auto solved = SolveShadow(s.plant, s.observations, options);
  ASSERT_TRUE(solved.ok()) << solved.error().ToString();
  EXPECT_TRUE(solved->shadow.landmarks[2].rejected);
  // Donner over the four exact landmarks: the camera is exact; with the bumped
  // one it would be centimetres off (checked below with the paper's step alone).
  EXPECT_LT(CameraPositionError(solved->shadow, s), 1e-6);
  const std::vector<LandmarkObservation> all = solve_test::SceneLandmarks(s);
  const auto with_bumped = SolvePaperCamera(all);
  ASSERT_TRUE(with_bumped.ok());
  EXPECT_GT((with_bumped->resection.plant_from_camera.translation - s.plant_from_camera.translation).norm(), 0.01);
  const PlanarPose f1 = s.facility_truth[0];
  EXPECT_LT((solved->shadow.facilities[0].plant_from_facility.position - f1.position).head<2>().norm(), 1e-6);
}

TEST(SolveShadow, UnseenLandmarksAndFacilitiesAreListedNotInvented) {
  SolveScene s = MakeSolveScene();
  // Drop L5 (tag 104) and F2 (tag 11); add a rough sighting, which solving ignores.
  auto& tags = s.observations.tags;
  tags.erase(std::remove_if(tags.begin(), tags.end(), [](const TagObservation& t) { return t.tag_id == 104 || t.tag_id == 11; }),
             tags.end());
  TagObservation rough = tags[0];
  rough.phase = ScanPhase::kRough;
  rough.centre += Eigen::Vector2d(300.0, -200.0);
  tags.push_back(rough);
  const auto solved = SolveShadow(s.plant, s.observations);
  ASSERT_TRUE(solved.ok()) << solved.error().ToString();
  const Shadow& shadow = solved->shadow;
  EXPECT_LT(CameraPositionError(shadow, s), 1e-6);
  ASSERT_EQ(shadow.landmarks.size(), 5u);
  const LandmarkResult& l5 = shadow.landmarks.back();  // the seen ones first, then the unseen
  EXPECT_EQ(l5.id, "L5");
  EXPECT_FALSE(l5.found);
  EXPECT_FALSE(l5.rejected);
  EXPECT_EQ(l5.message, "not seen");
  EXPECT_TRUE(HasMessage(*solved, "landmark L5 (tag 104) was not seen"));
  const FacilityResult* f2 = shadow.FindFacility("F2");
  ASSERT_NE(f2, nullptr);
  EXPECT_FALSE(f2->found);
  EXPECT_EQ(f2->observations, 0);
  EXPECT_TRUE(HasMessage(*solved, "facility F2 (facility F2): its tag 11 was not seen; no pose"));
  EXPECT_TRUE(shadow.FindFacility("F1")->found);
  EXPECT_EQ(solved->messages.size(), 2u);
}

TEST(SolveShadow, FewerThanThreeLandmarksNameTheMissingOnes) {
  SolveScene s = MakeSolveScene();
  auto& tags = s.observations.tags;
  tags.erase(std::remove_if(tags.begin(), tags.end(), [](const TagObservation& t) { return t.tag_id >= 102 && t.tag_id <= 104; }),
             tags.end());
  for (SolveMethod method : {SolveMethod::kAdjusted, SolveMethod::kPaper}) {
    SolveOptions options;
    options.method = method;
    const auto solved = SolveShadow(s.plant, s.observations, options);
    ASSERT_FALSE(solved.ok());
    EXPECT_EQ(solved.error().code, ErrorCode::kDegenerate);
    EXPECT_EQ(solved.error().message,
              "only 2 of 5 landmarks were seen; at least 3 are needed for the camera pose. Not seen: L3 (tag 102); "
              "L4 (tag 103); L5 (tag 104);");
  }
}

TEST(SolveShadow, SeveralSightingsOfAMarkAreCombinedByTheirInformation) {
  const SolveScene s = MakeSolveScene();
  // F3 seen a second time at a wider zoom (a quarter of the focal length: the
  // pixel noise weighs four times more), aimed 0.4 m beside it.
  const PlanarPose marker = s.facility_truth[2] * s.plant.facilities[2].facility_from_marker;
  Intrinsics wide = solve_test::SceneIntrinsics();
  wide.fx = wide.fy = 2000.0;
  const TagObservation second = solve_test::RenderTag(
      s.plant_from_camera, 12, marker.position, solve_test::FaceUpCorners(marker.position, marker.yaw, s.plant.markers.QuadEdge()),
      marker.position + Eigen::Vector3d(0.4, 0.0, 0.0), wide);
  SolveScene both = s, only_second = s;
  both.observations.tags.push_back(second);
  only_second.observations.tags.back() = second;  // F3's tag is the last one
  const auto a = SolveShadow(s.plant, s.observations);
  const auto b = SolveShadow(only_second.plant, only_second.observations);
  const auto ab = SolveShadow(both.plant, both.observations);
  ASSERT_TRUE(a.ok() && b.ok() && ab.ok());
  const FacilityResult& fa = a->shadow.facilities[2];
  const FacilityResult& fb = b->shadow.facilities[2];
  const FacilityResult& fab = ab->shadow.facilities[2];
  EXPECT_EQ(fab.observations, 2);
  EXPECT_LT((fab.plant_from_facility.position - s.facility_truth[2].position).head<2>().norm(), 1e-6);
  // The sightings' covariances differ (the second is the less precise) ...
  EXPECT_GT(fb.SigmaYaw(), 1.1 * fa.SigmaYaw());
  EXPECT_GT((fa.covariance - fb.covariance).norm(), 0.1 * fa.covariance.norm());
  // ... and combine as independent information: C = (C_a^-1 + C_b^-1)^-1.
  const Eigen::Matrix3d expected = (fa.covariance.inverse() + fb.covariance.inverse()).inverse();
  EXPECT_LT((fab.covariance - expected).norm(), 1e-9 * expected.norm());
  EXPECT_EQ(ab->shadow.facilities[0].covariance, a->shadow.facilities[0].covariance);  // the others untouched
}

TEST(SolveShadow, MountingSigmaEntersTheFacilitySigma) {
  // The plant file's per-facility mounting σ; the height assumed, so only x, y take it.
  const SolveScene s = MakeSolveScene();
  Plant loose = s.plant;
  for (Facility& f : loose.facilities) f.mounting_sigma_position = 0.02;
  SolveOptions assumed;
  assumed.height = HeightMode::kAssumed;
  const auto base = SolveShadow(s.plant, s.observations, assumed);
  const auto wide = SolveShadow(loose, s.observations, assumed);
  ASSERT_TRUE(base.ok() && wide.ok());
  for (size_t k = 0; k < 3; ++k) {
    const double sb = base->shadow.facilities[k].SigmaXy(), sw = wide->shadow.facilities[k].SigmaXy();
    // σ² grows by the extra mounting variance, 2 (0.02² - 0.002²), to first order.
    EXPECT_NEAR(sw * sw - sb * sb, 2.0 * (0.02 * 0.02 - 0.002 * 0.002), 1e-6);
  }
}

TEST(SolveShadow, BadInputIsRefused) {
  const SolveScene s = MakeSolveScene();
  Plant bad_mount = s.plant;
  bad_mount.facilities[0].mounting_sigma_yaw = -1.0;
  EXPECT_EQ(SolveShadow(bad_mount, s.observations).error().code, ErrorCode::kInvalidArgument);
  SolveOptions bad;
  bad.min_corner_sigma_px = -1.0;
  EXPECT_EQ(SolveShadow(s.plant, s.observations, bad).error().code, ErrorCode::kInvalidArgument);
  Observations no_sigma = s.observations;
  no_sigma.angular_sigma = 0.0;
  const auto r = SolveShadow(s.plant, no_sigma);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("angular_sigma_deg must be > 0"), std::string::npos);
  Observations bad_k = s.observations;
  bad_k.tags[0].intrinsics.fx = 0.0;
  EXPECT_FALSE(SolveShadow(s.plant, bad_k).ok());
}

TEST(SolveMethod, ParsesAndPrints) {
  EXPECT_EQ(*ParseSolveMethod("paper"), SolveMethod::kPaper);
  EXPECT_EQ(*ParseSolveMethod("adjusted"), SolveMethod::kAdjusted);
  EXPECT_STREQ(ToString(SolveMethod::kPaper), "paper");
  EXPECT_STREQ(ToString(SolveMethod::kAdjusted), "adjusted");
  const auto bad = ParseSolveMethod("Paper");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "method \"Paper\": expected adjusted or paper");
}

}  // namespace
}  // namespace plantshadow
