#include "plantshadow/geometry/facility_uncertainty.h"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/adjusted_resection.h"

namespace plantshadow {

double PlanarEstimate::SigmaX() const { return std::sqrt(covariance(0, 0)); }
double PlanarEstimate::SigmaY() const { return std::sqrt(covariance(1, 1)); }
double PlanarEstimate::SigmaYaw() const { return std::sqrt(covariance(2, 2)); }
double PlanarEstimate::SigmaRadial() const { return std::sqrt(covariance(0, 0) + covariance(1, 1)); }

Result<PlanarEstimate> MarkerPoseWithCovariance(const CameraPoseWithCovariance& camera, const MarkerSighting& s) {
  const Eigen::Vector3d& u = s.bearing_in_camera;
  if (!u.allFinite() || std::abs(u.norm() - 1.0) > 1e-6) {
    return MakeError(ErrorCode::kInvalidArgument, "marker sighting: bearing must be a finite unit vector");
  }
  if (!std::isfinite(s.marker_height) || !std::isfinite(s.marker_yaw_in_plant)) {
    return MakeError(ErrorCode::kInvalidArgument, "marker sighting: marker height and yaw must be finite");
  }
  if (!(s.sigma_pan >= 0.0) || !(s.sigma_tilt >= 0.0) || !(s.sigma_marker_yaw >= 0.0) || !std::isfinite(s.sigma_pan) ||
      !std::isfinite(s.sigma_tilt) || !std::isfinite(s.sigma_marker_yaw)) {
    return MakeError(ErrorCode::kInvalidArgument, "marker sighting: sigmas must be finite and >= 0");
  }
  const Eigen::Matrix<double, 6, 6>& cov = camera.covariance;
  if (!cov.allFinite() || (cov - cov.transpose()).norm() > 1e-9 * std::max(1e-30, cov.norm()) ||
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(cov).eigenvalues().minCoeff() < -1e-12 * cov.norm()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "camera pose covariance must be finite, symmetric and positive semi-definite");
  }
  const Eigen::Matrix3d r = camera.plant_from_camera.RotationMatrix();
  const Eigen::Vector3d c = camera.plant_from_camera.translation;
  const Eigen::Vector3d w = r * u;
  const double depth = s.marker_height - c.z();
  if (std::abs(w.z()) < 1e-9) {
    return MakeError(ErrorCode::kDegenerate, "marker sighting: the ray is parallel to the marker plane z = " +
                                                 std::to_string(s.marker_height) + " m");
  }
  const double scale = depth / w.z();
  if (!(scale > 0.0)) {
    return MakeError(ErrorCode::kDegenerate, "marker sighting: the marker plane z = " + std::to_string(s.marker_height) +
                                                 " m lies behind the camera along this ray");
  }
  PlanarEstimate out;
  out.position = c + scale * w;
  out.position.z() = s.marker_height;
  out.yaw = WrapAngle(s.marker_yaw_in_plant);
  // d x_xy / d w (2x3) and / d c.
  Eigen::Matrix<double, 2, 3> d_w;
  d_w << scale, 0.0, -scale * w.x() / w.z(),  //
      0.0, scale, -scale * w.y() / w.z();
  Eigen::Matrix<double, 3, 6> j_pose = Eigen::Matrix<double, 3, 6>::Zero();
  Eigen::Matrix3d skew_w;
  skew_w << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  j_pose.block<2, 3>(0, 0) = d_w * (-skew_w);  // w = Exp(dtheta) R u  ->  dw = -[w]x dtheta
  j_pose(0, 3) = 1.0;
  j_pose(1, 4) = 1.0;
  j_pose(0, 5) = -w.x() / w.z();
  j_pose(1, 5) = -w.y() / w.z();
  j_pose(2, 2) = 1.0;  // a flat marker's yaw follows the camera's rotation about plant z
  const BearingTangent tan = TangentOfBearing(u, s.sigma_pan, s.sigma_tilt);
  const Eigen::Matrix<double, 2, 2> j_u = d_w * r * tan.basis;
  out.covariance = j_pose * cov * j_pose.transpose();
  out.covariance.topLeftCorner<2, 2>() += j_u * tan.sigma.cwiseAbs2().asDiagonal() * j_u.transpose();
  out.covariance(2, 2) += s.sigma_marker_yaw * s.sigma_marker_yaw;
  return out;
}

Result<FacilityEstimate> FacilityPoseWithCovariance(const CameraPoseWithCovariance& camera, const MarkerSighting& sighting,
                                                    const MarkerMounting& mounting) {
  auto marker = MarkerPoseWithCovariance(camera, sighting);
  if (!marker.ok()) return marker.error();
  return FacilityFromMarkerEstimate(*marker, mounting);
}

Result<FacilityEstimate> FacilityFromMarkerEstimate(const PlanarEstimate& marker, const MarkerMounting& mounting) {
  if (!mounting.facility_from_marker.position.allFinite() || !std::isfinite(mounting.facility_from_marker.yaw) ||
      !(mounting.sigma_position >= 0.0) || !(mounting.sigma_yaw >= 0.0) || !std::isfinite(mounting.sigma_position) ||
      !std::isfinite(mounting.sigma_yaw)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "marker mounting: facility_from_marker must be finite and its sigmas finite and >= 0");
  }
  FacilityEstimate out;
  out.marker = marker;
  const PlanarPose plant_from_marker{out.marker.position, out.marker.yaw};
  const PlanarPose plant_from_facility = plant_from_marker * Inverse(mounting.facility_from_marker);
  out.facility.position = plant_from_facility.position;
  out.facility.yaw = plant_from_facility.yaw;
  // p_f = p_m - Rz(gamma_f) t_fm, gamma_f = gamma_m - gamma_fm.
  const double gf = plant_from_facility.yaw;
  const Eigen::Vector2d t = mounting.facility_from_marker.position.head<2>();
  const Eigen::Matrix2d rz = Eigen::Rotation2Dd(gf).toRotationMatrix();
  Eigen::Matrix2d drz;
  drz << -std::sin(gf), -std::cos(gf), std::cos(gf), -std::sin(gf);
  const Eigen::Vector2d d_gamma = -drz * t;
  Eigen::Matrix3d j_marker = Eigen::Matrix3d::Identity();
  j_marker.block<2, 1>(0, 2) = d_gamma;
  // Mounting parameters (t_x, t_y, gamma_fm).
  Eigen::Matrix3d j_mount = Eigen::Matrix3d::Zero();
  j_mount.block<2, 2>(0, 0) = -rz;
  j_mount.block<2, 1>(0, 2) = -d_gamma;
  j_mount(2, 2) = -1.0;
  const Eigen::Vector3d mount_var(mounting.sigma_position * mounting.sigma_position,
                                  mounting.sigma_position * mounting.sigma_position,
                                  mounting.sigma_yaw * mounting.sigma_yaw);
  out.facility.covariance = j_marker * out.marker.covariance * j_marker.transpose() +
                            j_mount * mount_var.asDiagonal() * j_mount.transpose();
  return out;
}

}  // namespace plantshadow
