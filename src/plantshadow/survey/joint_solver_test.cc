#include "plantshadow/survey/joint_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "plantshadow/core/units.h"
#include "plantshadow/plant/cameras.h"
#include "plantshadow/testing/joint_test_util.h"

namespace plantshadow {
namespace {

using ::testing::HasSubstr;
using joint_test::JointScene;
using joint_test::JointSceneOptions;
using joint_test::MakeJointScene;

double XyError(const JointScene& s, size_t f, const FacilityResult& r) {
  return (r.plant_from_facility.position.head<2>() - s.facility_truth[f].position.head<2>()).norm();
}

TEST(ChiSquareSurvival, MatchesTabulatedQuantiles) {
  EXPECT_NEAR(ChiSquareSurvivalEvenDof(13.8155, 2), 0.001, 1e-6);
  EXPECT_NEAR(ChiSquareSurvivalEvenDof(9.48773, 4), 0.05, 1e-6);
  EXPECT_NEAR(ChiSquareSurvivalEvenDof(16.919, 10), 0.076176, 1e-5);
  EXPECT_NEAR(ChiSquareSurvivalEvenDof(18.4668, 4), 0.001, 1e-6);
  EXPECT_EQ(ChiSquareSurvivalEvenDof(0.0, 6), 1.0);
}

TEST(JointSolver, NoiseFreeObservationsGiveTheTruthEverywhere) {
  JointSceneOptions o;
  o.noise = false;
  const JointScene s = MakeJointScene(o);
  auto joint = SolveJointShadow(s.plant, s.units);
  ASSERT_TRUE(joint.ok()) << joint.error().ToString();
  ASSERT_EQ(joint->cameras.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const Rigid3d& est = joint->cameras[k].pose.plant_from_camera;
    EXPECT_LT((est.translation - s.camera_truth[k].translation).norm(), 1e-6) << joint->cameras[k].id;
    EXPECT_LT(est.rotation.angularDistance(s.camera_truth[k].rotation), 1e-8) << joint->cameras[k].id;
  }
  EXPECT_FALSE(joint->cameras[0].through_tie_marks);
  EXPECT_TRUE(joint->cameras[2].through_tie_marks);  // CAM3 sees L6, L7 only
  EXPECT_EQ(joint->cameras[2].landmarks, (std::vector<std::string>{"L6", "L7"}));
  EXPECT_GE(joint->cameras[2].tie_marks, 10);
  int ties = 0;
  for (size_t f = 0; f < s.plant.facilities.size(); ++f) {
    const FacilityResult& r = joint->shadow.facilities[f];
    ASSERT_TRUE(r.found) << r.id;
    EXPECT_LT(XyError(s, f, r), 1e-5) << r.id;
    EXPECT_LT(std::abs(WrapAngle(r.plant_from_facility.yaw - s.facility_truth[f].yaw)), 1e-6) << r.id;
    const JointFacilityReport& rep = joint->facilities[f];
    EXPECT_EQ(rep.cameras, r.cameras);
    if (rep.tie_mark) {
      ++ties;
      EXPECT_GE(rep.cameras.size(), 2u);
      // Intersected from two rays: the mark's height comes out, it is not assumed.
      EXPECT_NEAR(rep.marker_z, s.plant.facilities[f].facility_from_marker.position.z(), 1e-5) << r.id;
    }
  }
  EXPECT_GE(ties, 20);  // 24 in this scene: the zones two cameras reach
  for (const auto& l : joint->landmarks) EXPECT_FALSE(l.rejected) << l.id;
  ASSERT_EQ(joint->shadow.cameras.size(), 3u);
  EXPECT_EQ(joint->shadow.cameras[1].id, "CAM2");
}

// Joint against each camera solved alone, on the same noisy observations.
TEST(JointSolver, OverlapZonesBeatEachCameraAloneAndSigmaIsHonest) {
  double joint_sum2 = 0.0, alone_sum2 = 0.0, nees = 0.0;
  int overlap = 0, all = 0;
  for (unsigned seed : {11u, 12u, 13u}) {
    JointSceneOptions o;
    o.seed = seed;
    const JointScene s = MakeJointScene(o);
    auto joint = SolveJointShadow(s.plant, s.units);
    ASSERT_TRUE(joint.ok()) << joint.error().ToString();
    std::vector<Solution> alone;
    for (size_t k = 0; k < 2; ++k) {  // CAM3 cannot be solved alone (2 landmarks)
      auto one = PlantForCamera(s.plant, s.plant.cameras[k].id);
      ASSERT_TRUE(one.ok());
      auto solved = SolveShadow(*one, s.units[k]);
      ASSERT_TRUE(solved.ok()) << solved.error().ToString();
      alone.push_back(*solved);
    }
    for (size_t f = 0; f < s.plant.facilities.size(); ++f) {
      const FacilityResult& j = joint->shadow.facilities[f];
      if (!j.found) continue;
      const double e = XyError(s, f, j);
      const Eigen::Vector2d d = j.plant_from_facility.position.head<2>() - s.facility_truth[f].position.head<2>();
      nees += d.dot(j.covariance.block<2, 2>(0, 0).inverse() * d) / 2.0;
      ++all;
      if (joint->facilities[f].cameras != std::vector<std::string>{"CAM1", "CAM2"}) continue;
      for (const Solution& a : alone) {
        const FacilityResult& r = a.shadow.facilities[f];
        ASSERT_TRUE(r.found);
        alone_sum2 += XyError(s, f, r) * XyError(s, f, r);
        joint_sum2 += e * e;
        ++overlap;
      }
    }
  }
  ASSERT_GE(overlap, 30);
  const double joint_rms = std::sqrt(joint_sum2 / overlap), alone_rms = std::sqrt(alone_sum2 / overlap);
  EXPECT_LT(joint_rms, 0.7 * alone_rms) << "joint " << joint_rms * 1e3 << " mm, alone " << alone_rms * 1e3 << " mm";
  EXPECT_LT(joint_rms, 0.010);
  const double mean_nees = nees / all;  // mean (error / sigma)^2 per axis: 1 if the covariance is honest
  EXPECT_GT(mean_nees, 0.4);
  EXPECT_LT(mean_nees, 2.0);
}

TEST(JointSolver, ALandmarkBumpedBetweenTwoCamerasIsRejectedByName) {
  for (unsigned seed : {21u, 22u, 23u}) {
    JointSceneOptions o;
    o.seed = seed;
    o.bumped = 3;  // L4, seen by CAM1 and CAM2
    o.bump = 0.2;
    const JointScene s = MakeJointScene(o);
    auto joint = SolveJointShadow(s.plant, s.units);
    ASSERT_TRUE(joint.ok()) << joint.error().ToString();
    for (const auto& l : joint->landmarks) EXPECT_EQ(l.rejected, l.id == "L4") << l.id << " seed " << seed;
    EXPECT_EQ(joint->landmarks[3].cameras, (std::vector<std::string>{"CAM1", "CAM2"}));
    bool named = false;
    for (const auto& m : joint->messages) named = named || m.find("landmark L4 (tag 503) rejected") != std::string::npos;
    EXPECT_TRUE(named);
    EXPECT_TRUE(joint->shadow.landmarks[3].rejected);
    double worst = 0.0;
    for (size_t f = 0; f < s.plant.facilities.size(); ++f)
      worst = std::max(worst, XyError(s, f, joint->shadow.facilities[f]));
    EXPECT_LT(worst, 0.03) << "seed " << seed;
    // Without rejection the bump spoils the layout: the test above is not vacuous.
    JointSolveOptions keep;
    keep.reject_outliers = false;
    auto kept = SolveJointShadow(s.plant, s.units, keep);
    ASSERT_TRUE(kept.ok());
    double worst_kept = 0.0;
    for (size_t f = 0; f < s.plant.facilities.size(); ++f)
      worst_kept = std::max(worst_kept, XyError(s, f, kept->shadow.facilities[f]));
    EXPECT_GT(worst_kept, worst);
  }
}

TEST(JointSolver, RefusesWhatItCannotSolve) {
  JointScene s = MakeJointScene();
  std::vector<Observations> units = s.units;
  units[1].camera_id = "CAM9";
  auto r = SolveJointShadow(s.plant, units);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("camera \"CAM9\": the plant has no such camera (its cameras: CAM1, CAM2, CAM3)"));
  units = s.units;
  units[2].camera_id = "CAM1";
  r = SolveJointShadow(s.plant, units);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("camera \"CAM1\" given twice"));
  // CAM3 alone with CAM1 (no CAM2): 2 landmarks, no tie marks with a solved camera.
  units = {s.units[0], s.units[2]};
  r = SolveJointShadow(s.plant, units);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("camera CAM3 cannot be solved: it sees 2 landmark(s) and 0 tie mark(s)"));
  // A camera missing altogether is reported, the others solved.
  units = {s.units[0], s.units[1]};
  auto partial = SolveJointShadow(s.plant, units);
  ASSERT_TRUE(partial.ok()) << partial.error().ToString();
  bool said = false;
  for (const auto& m : partial->messages) said = said || m.find("camera CAM3 has no observations") != std::string::npos;
  EXPECT_TRUE(said);
  Plant one = *PlantForCamera(s.plant, "CAM1");
  EXPECT_FALSE(SolveJointShadow(one, {s.units[0]}).ok());
}

}  // namespace
}  // namespace plantshadow
