#include "plantshadow/geometry/donner_resection.h"

#include <random>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {
namespace {

std::vector<LandmarkBearing> Observe(const Rigid3d& plant_from_camera, const std::vector<Eigen::Vector3d>& x) {
  const Rigid3d camera_from_plant = Inverse(plant_from_camera);
  std::vector<LandmarkBearing> out;
  for (size_t i = 0; i < x.size(); ++i) {
    out.push_back({"L" + std::to_string(i + 1), x[i], (camera_from_plant * x[i]).normalized()});
  }
  return out;
}

// A 20 m x 15 m hall, landmarks on walls and columns at about 3 m.
std::vector<Eigen::Vector3d> HallLandmarks(int n) {
  const std::vector<Eigen::Vector3d> all = {
      {0.1, 2.0, 3.1},  {19.9, 3.0, 2.9}, {5.0, 14.9, 3.0}, {15.0, 0.1, 3.2}, {12.0, 14.9, 2.8}, {6.0, 5.0, 3.0},
      {14.0, 10.0, 3.1}, {0.1, 12.0, 2.7}, {19.9, 12.5, 3.3}, {9.8, 0.1, 3.0}, {6.0, 10.0, 2.9}, {14.0, 5.0, 3.05}};
  return {all.begin(), all.begin() + n};
}

void ExpectPose(const DonnerResection& r, const Rigid3d& truth, double tol) {
  EXPECT_LT((r.plant_from_camera.translation - truth.translation).norm(), tol);
  EXPECT_LT(RotationAngleBetween(r.plant_from_camera.RotationMatrix(), truth.RotationMatrix()), tol);
  EXPECT_NEAR(r.plant_from_camera_sim3.scale, 1.0, tol);
}

TEST(DonnerResection, CeilingCameraExactRecovery) {
  for (double yaw_deg : {0.0, 37.0, -120.0, 179.0}) {
    // Camera 7 m up, z down: plant_from_camera = Rz(yaw) * Rx(pi).
    const Rigid3d truth(Eigen::Matrix3d(RotZ(DegToRad(yaw_deg)) * RotX(kPi)), Eigen::Vector3d(9.5, 7.2, 7.0));
    for (int n : {3, 5, 12}) {
      const auto obs = Observe(truth, HallLandmarks(n));
      const Result<DonnerResection> r = SolveDonnerResection(obs);
      ASSERT_TRUE(r.ok()) << r.error().ToString();
      ExpectPose(*r, truth, 1e-9);
      EXPECT_LT(r->helmert_rms, 1e-9);
      ASSERT_EQ(r->ray_lengths.size(), static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(r->ray_lengths[i], (obs[i].x_in_plant - truth.translation).norm(), 1e-9);
      }
      EXPECT_EQ(r->distance_residuals.size(), static_cast<size_t>(n * (n - 1) / 2));
      EXPECT_NEAR(r->alpha_beta_gamma.z(), WrapAngle(DegToRad(yaw_deg)), 1e-9) << yaw_deg;
      if (n > 3) {
        EXPECT_FALSE(r->ambiguous);
      }
    }
  }
}

TEST(DonnerResection, RandomPosesExactRecovery) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int ambiguous_minimal = 0;
  int other_solution = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
    const Rigid3d truth(q.normalized(), Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10.0);
    for (int n : {3, 5, 12}) {
      std::vector<Eigen::Vector3d> x;
      for (int i = 0; i < n; ++i) x.push_back(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 12.0);
      DonnerResectionOptions options;
      // The minimal case has up to four exact solutions; the hint (20 deg off
      // the true pan axis) picks one, as a rough mounting direction would.
      options.pan_axis_hint_in_plant =
          truth.rotation * (Eigen::AngleAxisd(DegToRad(20.0), Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ());
      const Result<DonnerResection> r = SolveDonnerResection(Observe(truth, x), options);
      ASSERT_TRUE(r.ok()) << r.error().ToString();
      if (n == 3 && r->ambiguous) ++ambiguous_minimal;
      if (n == 3 && RotationAngleBetween(r->plant_from_camera.RotationMatrix(), truth.RotationMatrix()) > 1e-6) {
        // Another Grunert solution lay nearer the hint: allowed only when ambiguous.
        EXPECT_TRUE(r->ambiguous);
        ++other_solution;
        continue;
      }
      ExpectPose(*r, truth, 1e-9);
    }
  }
  EXPECT_GT(ambiguous_minimal, 0);  // the minimal case really is ambiguous sometimes
  EXPECT_LE(other_solution, 3) << ambiguous_minimal;  // and the hint mostly picks the truth
}

TEST(DonnerResection, NoisyBearingsGiveMillimetres) {
  // 0.01 deg bearing noise (the paper's pan repeatability), 5 landmarks.
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, DegToRad(0.01));
  const Rigid3d truth(Eigen::Matrix3d(RotZ(0.4) * RotX(kPi)), Eigen::Vector3d(9.5, 7.2, 7.0));
  auto obs = Observe(truth, HallLandmarks(5));
  for (auto& o : obs) {
    o.bearing_in_camera = (o.bearing_in_camera + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).normalized();
  }
  const Result<DonnerResection> r = SolveDonnerResection(obs);
  ASSERT_TRUE(r.ok());
  EXPECT_LT((r->plant_from_camera.translation - truth.translation).norm(), 0.02);
  EXPECT_LT(RotationAngleBetween(r->plant_from_camera.RotationMatrix(), truth.RotationMatrix()), DegToRad(0.05));
  EXPECT_GT(r->helmert_rms, 0.0);
  EXPECT_LT(r->helmert_rms, 0.01);
}

TEST(DonnerResection, DegenerateInputNamesTheLandmark) {
  const Rigid3d truth(Eigen::Matrix3d(RotX(kPi)), Eigen::Vector3d(9.5, 7.2, 7.0));
  auto obs = Observe(truth, HallLandmarks(5));
  EXPECT_EQ(SolveDonnerResection({obs[0], obs[1]}).error().code, ErrorCode::kDegenerate);

  auto bad = obs;
  bad[2].bearing_in_camera.x() = std::nan("");
  auto r = SolveDonnerResection(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.error().message.find("'L3'"), std::string::npos) << r.error().message;

  bad = obs;
  bad[4].x_in_plant.z() = std::numeric_limits<double>::infinity();
  r = SolveDonnerResection(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("'L5'"), std::string::npos) << r.error().message;

  bad = obs;
  bad[1].bearing_in_camera *= 1.1;
  r = SolveDonnerResection(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("unit"), std::string::npos);
  EXPECT_NE(r.error().message.find("'L2'"), std::string::npos);

  bad = obs;
  bad[3].x_in_plant = bad[0].x_in_plant;
  bad[3].bearing_in_camera = bad[0].bearing_in_camera;
  r = SolveDonnerResection(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(r.error().message.find("'L1' and landmark 'L4'"), std::string::npos) << r.error().message;

  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 4; ++i) line.push_back(Eigen::Vector3d(1.0 + 4.0 * i, 3.0, 3.0));
  r = SolveDonnerResection(Observe(truth, line));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(r.error().message.find("one line"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow
