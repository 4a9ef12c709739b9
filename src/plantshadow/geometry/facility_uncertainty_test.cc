#include "plantshadow/geometry/facility_uncertainty.h"

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/bearing.h"

namespace plantshadow {
namespace {

CameraPoseWithCovariance TrueCamera() {
  CameraPoseWithCovariance cam;
  cam.plant_from_camera = Rigid3d(Eigen::Matrix3d(RotZ(0.4) * RotX(kPi) * RotY(DegToRad(0.7))), Eigen::Vector3d(10.2, 7.3, 7.0));
  // A realistic, correlated covariance (rad, m): ~0.03 deg, ~3 mm.
  Eigen::Matrix<double, 6, 6> a;
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) a(i, j) = g(rng);
  Eigen::Matrix<double, 6, 1> scale;
  scale << 5e-4, 5e-4, 5e-4, 3e-3, 3e-3, 3e-3;
  const Eigen::Matrix<double, 6, 6> corr = (a * a.transpose() / 6.0 + Eigen::Matrix<double, 6, 6>::Identity()) / 2.0;
  cam.covariance = scale.asDiagonal() * corr * scale.asDiagonal();
  return cam;
}

TEST(FacilityUncertainty, NoiseFreeIntersectionHitsTheMarker) {
  const auto cam = TrueCamera();
  const Eigen::Vector3d marker(13.0, 2.5, 1.1);
  MarkerSighting s;
  s.bearing_in_camera = (Inverse(cam.plant_from_camera) * marker).normalized();
  s.marker_height = 1.1;
  s.marker_yaw_in_plant = kPi;
  MarkerMounting m;
  m.facility_from_marker = PlanarPose{Eigen::Vector3d(0.3, -0.2, 1.1), 0.5};
  const auto est = FacilityPoseWithCovariance(cam, s, m);
  ASSERT_TRUE(est.ok()) << est.error().ToString();
  EXPECT_LT((est->marker.position - marker).norm(), 1e-12);
  const PlanarPose back = PlanarPose{est->facility.position, est->facility.yaw} * m.facility_from_marker;
  EXPECT_LT((back.position.head<2>() - marker.head<2>()).norm(), 1e-12);
  EXPECT_NEAR(WrapAngle(back.yaw - kPi), 0.0, 1e-12);
}

TEST(FacilityUncertainty, FirstOrderCovarianceMatchesMonteCarlo) {
  const auto cam = TrueCamera();
  const Eigen::Matrix3d r_true = cam.plant_from_camera.RotationMatrix();
  const Eigen::Vector3d c_true = cam.plant_from_camera.translation;
  const PlanarPose facility_true{Eigen::Vector3d(14.0, 1.5, 0.0), kPi};
  MarkerMounting mount;
  mount.facility_from_marker = PlanarPose{Eigen::Vector3d(0.4, 0.25, 1.0), 0.0};
  const double sigma_angle = DegToRad(0.01);
  const double sigma_marker_yaw = DegToRad(0.3);

  // Prediction at the truth.
  const PlanarPose marker_true = facility_true * mount.facility_from_marker;
  MarkerSighting s0;
  s0.bearing_in_camera = (Inverse(cam.plant_from_camera) * marker_true.position).normalized();
  s0.sigma_pan = s0.sigma_tilt = sigma_angle;
  s0.marker_height = marker_true.position.z();
  s0.marker_yaw_in_plant = marker_true.yaw;
  s0.sigma_marker_yaw = sigma_marker_yaw;
  const auto pred = FacilityPoseWithCovariance(cam, s0, mount);
  ASSERT_TRUE(pred.ok());

  std::mt19937 rng(12345);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Matrix<double, 6, 6> l = cam.covariance.llt().matrixL();
  const int trials = 2000;
  std::vector<Eigen::Vector3d> errors;
  for (int t = 0; t < trials; ++t) {
    // The true mounting differs from the nominal one; the true marker follows it.
    PlanarPose mount_true = mount.facility_from_marker;
    mount_true.position.x() += mount.sigma_position * g(rng);
    mount_true.position.y() += mount.sigma_position * g(rng);
    mount_true.yaw += mount.sigma_yaw * g(rng);
    const PlanarPose marker = facility_true * mount_true;
    // Camera estimate error drawn from its covariance.
    Eigen::Matrix<double, 6, 1> z;
    for (int k = 0; k < 6; ++k) z(k) = g(rng);
    const Eigen::Matrix<double, 6, 1> d = l * z;
    CameraPoseWithCovariance est_cam = cam;
    est_cam.plant_from_camera =
        Rigid3d(Eigen::Matrix3d(Eigen::AngleAxisd(d.head<3>().norm(), d.head<3>().normalized()) * r_true),
                c_true + d.tail<3>());
    // Measured pan/tilt from the true camera, with noise.
    PanTilt pt = PanTiltFromBearing(r_true.transpose() * (marker.position - c_true));
    pt.pan += sigma_angle * g(rng);
    pt.tilt += sigma_angle * g(rng);
    MarkerSighting s = s0;
    s.bearing_in_camera = BearingFromPanTilt(pt);
    // The marker's x axis seen in the camera, then mapped by the estimated camera.
    const Eigen::Vector3d x_axis_in_camera = r_true.transpose() * Eigen::Vector3d(std::cos(marker.yaw), std::sin(marker.yaw), 0.0);
    s.marker_yaw_in_plant = YawOf(Eigen::Matrix3d(est_cam.plant_from_camera.RotationMatrix() *
                                                  Eigen::Matrix3d(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), x_axis_in_camera)))) +
                            sigma_marker_yaw * g(rng);
    const auto est = FacilityPoseWithCovariance(est_cam, s, mount);
    ASSERT_TRUE(est.ok());
    errors.emplace_back(est->facility.position.x() - facility_true.position.x(),
                        est->facility.position.y() - facility_true.position.y(), WrapAngle(est->facility.yaw - facility_true.yaw));
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& e : errors) mean += e;
  mean /= trials;
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  for (const auto& e : errors) sample += (e - mean) * (e - mean).transpose();
  sample /= trials - 1;
  const Eigen::Matrix3d& p = pred->facility.covariance;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::sqrt(sample(k, k)) / std::sqrt(p(k, k)), 1.0, 0.10) << "axis " << k;
  }
  // Correlation x-yaw (the mounting offset rotates with yaw) is predicted too.
  const double corr_pred = p(0, 2) / std::sqrt(p(0, 0) * p(2, 2));
  const double corr_mc = sample(0, 2) / std::sqrt(sample(0, 0) * sample(2, 2));
  EXPECT_NEAR(corr_mc, corr_pred, 0.1);
  // The prediction is not trivially small or large: millimetres.
  EXPECT_GT(pred->facility.SigmaRadial(), 1e-3);
  EXPECT_LT(pred->facility.SigmaRadial(), 5e-2);
  // And the marker yaw sigma combines the measurement and the camera's yaw sigma.
  EXPECT_NEAR(pred->marker.SigmaYaw(), std::sqrt(sigma_marker_yaw * sigma_marker_yaw + cam.covariance(2, 2)), 1e-12);
}

TEST(FacilityUncertainty, BadInputGivesTypedErrors) {
  const auto cam = TrueCamera();
  MarkerSighting s;
  s.bearing_in_camera = Eigen::Vector3d(0.0, 0.0, 1.0);
  s.marker_height = 8.0;  // above the camera: the plane is behind along a downward ray
  auto r = MarkerPoseWithCovariance(cam, s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kDegenerate);
  s.marker_height = 1.0;
  s.bearing_in_camera = Eigen::Vector3d(2.0, 0.0, 0.0);
  EXPECT_FALSE(MarkerPoseWithCovariance(cam, s).ok());
  s.bearing_in_camera = Eigen::Vector3d::UnitZ();
  s.sigma_pan = -1.0;
  EXPECT_FALSE(MarkerPoseWithCovariance(cam, s).ok());
  s.sigma_pan = 0.0;
  CameraPoseWithCovariance bad = cam;
  bad.covariance(0, 0) = -1.0;
  EXPECT_FALSE(MarkerPoseWithCovariance(bad, s).ok());
  // A horizontal ray never meets the plane.
  s.bearing_in_camera = (cam.plant_from_camera.RotationMatrix().transpose() * Eigen::Vector3d::UnitX()).normalized();
  r = MarkerPoseWithCovariance(cam, s);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("parallel"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow
