#include "plantshadow/geometry/ranged_mark.h"

#include <gtest/gtest.h>

#include <random>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/adjusted_resection.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {
namespace {

// A ceiling camera 6 m up, looking down (C's +z down), slightly yawed.
CameraPoseWithCovariance Camera() {
  CameraPoseWithCovariance c;
  c.plant_from_camera = Rigid3d(Eigen::Matrix3d(RotZ(0.3) * RotX(kPi)), Eigen::Vector3d(10.0, 8.0, 6.0));
  Eigen::Matrix<double, 6, 1> d;
  d << 2e-4, 2e-4, 3e-4, 0.004, 0.004, 0.006;
  // A fixed, seeded correlation (not Eigen's Random: its state depends on the tests run before).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Identity();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) a(i, j) += u(rng);
  c.covariance = d.asDiagonal() * (a * a.transpose()) * d.asDiagonal();
  return c;
}

// A face-up square tag of edge e centred at x (plant), corner bearings in C.
std::array<Eigen::Vector3d, 4> CornerBearings(const Rigid3d& plant_from_camera, const Eigen::Vector3d& x, double e,
                                              const Eigen::Matrix3d& tag_rotation) {
  std::array<Eigen::Vector3d, 4> out;
  const double h = e / 2;
  const Eigen::Vector3d corners[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  for (int i = 0; i < 4; ++i)
    out[i] = (Inverse(plant_from_camera) * (x + tag_rotation * corners[i])).normalized();
  return out;
}

TEST(RangedMark, RangeFromAnExactQuadIsExactAndAHiddenCornerShows) {
  const CameraPoseWithCovariance cam = Camera();
  const Eigen::Vector3d x(14.0, 3.0, 0.9);  // far off the nadir
  const Eigen::Matrix3d tilt = RotX(DegToRad(20.0)) * RotZ(0.4);  // any known plane
  const auto corners = CornerBearings(cam.plant_from_camera, x, 0.06, tilt);
  const Eigen::Vector3d centre = (Inverse(cam.plant_from_camera) * x).normalized();
  const Eigen::Vector3d normal = cam.plant_from_camera.RotationMatrix().transpose() * tilt.col(2);
  auto r = RangeFromQuad(corners, centre, normal, 0.06, 90.0, 0.1);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_NEAR(r->range, (x - cam.plant_from_camera.translation).norm(), 1e-9);
  EXPECT_LT(r->shape_residual, 1e-9);
  EXPECT_NEAR(r->relative_sigma, 0.1 / (90.0 * 0.06 / r->range), 1e-12);  // focal 90 px here
  // A printed scale of +0.5 %: the range reads 0.5 % short.
  const auto big = CornerBearings(cam.plant_from_camera, x, 0.06 * 1.005, tilt);
  EXPECT_NEAR(RangeFromQuad(big, centre, normal, 0.06, 90.0, 0.1)->range * 1.005,
              (x - cam.plant_from_camera.translation).norm(), 1e-9);
  auto off = corners;
  off[2] = (off[2] + Eigen::Vector3d(2e-3, 0, 0)).normalized();  // one corner far off
  EXPECT_GT(RangeFromQuad(off, centre, normal, 0.06, 90.0, 0.1)->shape_residual, 0.03);  // beyond QuadIsSquare's floor
  EXPECT_FALSE(RangeFromQuad(corners, centre, normal, 0.06, 0, 0.1).ok());
  // A tag tilted 0.5 deg off the plane assumed, seen 60 deg off its normal: the range stays within 0.05 %.
  const Eigen::Vector3d far(10.0 + 12.0 * std::cos(0.3), 8.0 + 12.0 * std::sin(0.3), 0.0);  // ~63 deg off the nadir
  const Eigen::Vector3d u_far = (Inverse(cam.plant_from_camera) * far).normalized();
  const Eigen::Vector3d up = cam.plant_from_camera.RotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  for (const Eigen::Matrix3d& tilted : {Eigen::Matrix3d(RotX(DegToRad(0.5))), Eigen::Matrix3d(RotY(DegToRad(0.5)))}) {
    auto t = RangeFromQuad(CornerBearings(cam.plant_from_camera, far, 0.06, tilted), u_far, up, 0.06, 900.0, 0.1);
    ASSERT_TRUE(t.ok());
    EXPECT_NEAR(t->range / (far - cam.plant_from_camera.translation).norm(), 1.0, 5e-4);
  }
}

TEST(RangedMark, WithoutARangeAndAnExactPriorItIsTheRayPlaneCut) {
  const CameraPoseWithCovariance cam = Camera();
  const Eigen::Vector3d x(12.5, 4.0, 1.1);
  MarkerSighting s;
  s.bearing_in_camera = (Inverse(cam.plant_from_camera) * x).normalized();
  s.sigma_pan = 8e-5;
  s.sigma_tilt = 6e-5;
  s.marker_height = 1.1;
  s.marker_yaw_in_plant = 0.7;
  s.sigma_marker_yaw = 0.002;
  auto plane = MarkerPoseWithCovariance(cam, s);
  ASSERT_TRUE(plane.ok());
  RangedMarkInput in;
  in.bearing_in_camera = s.bearing_in_camera;
  in.sigma_pan = s.sigma_pan;
  in.sigma_tilt = s.sigma_tilt;
  in.prior_height = 1.1;
  in.sigma_prior_height = 0.0;
  in.marker_yaw_in_plant = 0.7;
  in.sigma_marker_yaw = 0.002;
  auto ranged = MarkFromRangeAndPrior(cam, in);
  ASSERT_TRUE(ranged.ok()) << ranged.error().ToString();
  EXPECT_LT((ranged->planar.position - plane->position).norm(), 1e-9);
  EXPECT_LT((ranged->planar.covariance - plane->covariance).norm(), 1e-4 * plane->covariance.norm());
  EXPECT_LT(ranged->SigmaZ(), 1e-6);
}

TEST(RangedMark, CovarianceMatchesMonteCarloWithRangeAndPrior) {
  const CameraPoseWithCovariance cam = Camera();
  const Eigen::Vector3d x(15.5, 2.0, 0.85);  // ~ 55 deg off the nadir
  const Eigen::Vector3d u = (Inverse(cam.plant_from_camera) * x).normalized();
  const double range = (x - cam.plant_from_camera.translation).norm();
  RangedMarkInput in;
  in.bearing_in_camera = u;
  in.sigma_pan = in.sigma_tilt = 1e-4;
  in.range = range;
  in.sigma_range = 0.004;
  in.prior_height = 0.85;
  in.sigma_prior_height = 0.0075;
  auto predicted = MarkFromRangeAndPrior(cam, in);
  ASSERT_TRUE(predicted.ok());
  EXPECT_LT((predicted->planar.position - x).norm(), 1e-9);
  // Monte Carlo over every input: camera pose, bearing, range, prior.
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(cam.covariance);
  const BearingTangent t = TangentOfBearing(u, in.sigma_pan, in.sigma_tilt);
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  const int trials = 4000;
  for (int k = 0; k < trials; ++k) {
    Eigen::Matrix<double, 6, 1> z;
    for (int i = 0; i < 6; ++i) z(i) = n(rng);
    const Eigen::Matrix<double, 6, 1> d = llt.matrixL() * z;
    CameraPoseWithCovariance truth_cam = cam;  // the estimate errs by d about the truth
    const Eigen::Vector3d dt = d.head<3>();
    truth_cam.plant_from_camera = Rigid3d(Eigen::Matrix3d(Eigen::AngleAxisd(dt.norm(), dt.normalized()).toRotationMatrix() *
                                                          cam.plant_from_camera.RotationMatrix()),
                                          cam.plant_from_camera.translation + d.tail<3>());
    RangedMarkInput noisy = in;
    noisy.bearing_in_camera = (u + t.basis * Eigen::Vector2d(t.sigma(0) * n(rng), t.sigma(1) * n(rng))).normalized();
    noisy.range = range + in.sigma_range * n(rng);
    noisy.prior_height = 0.85 + *in.sigma_prior_height * n(rng);
    CameraPoseWithCovariance c = truth_cam;
    c.covariance.setZero();
    const Eigen::Vector3d e = MarkFromRangeAndPrior(c, noisy)->planar.position - predicted->planar.position;
    sum += e * e.transpose();
  }
  const Eigen::Matrix3d empirical = sum / trials;
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(std::sqrt(empirical(i, i)), std::sqrt(predicted->covariance_xyz(i, i)),
                0.1 * std::sqrt(predicted->covariance_xyz(i, i)))
        << "axis " << i;
  // The range adds information on the height: σ_z below the prior's alone (the camera's own z σ limits it here).
  RangedMarkInput prior_only = in;
  prior_only.range.reset();
  EXPECT_LT(predicted->SigmaZ(), 0.95 * MarkFromRangeAndPrior(cam, prior_only)->SigmaZ());
}

TEST(RangedMark, BadInputIsRefused) {
  const CameraPoseWithCovariance cam = Camera();
  RangedMarkInput in;
  EXPECT_EQ(MarkFromRangeAndPrior(cam, in).error().code, ErrorCode::kInvalidArgument);  // neither range nor prior
  in.sigma_prior_height = -1.0;
  EXPECT_EQ(MarkFromRangeAndPrior(cam, in).error().code, ErrorCode::kInvalidArgument);
  in.sigma_prior_height = 0.01;
  in.bearing_in_camera = Eigen::Vector3d(0, 0, -1);  // C's -z points up: the plane is behind
  EXPECT_EQ(MarkFromRangeAndPrior(cam, in).error().code, ErrorCode::kDegenerate);
}

}  // namespace
}  // namespace plantshadow
