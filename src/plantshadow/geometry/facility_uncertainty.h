// Facility pose and its uncertainty by first-order propagation from a solved
// camera (pose + 6x6 covariance) and one measure-mark sighting.
//
// Marker position (the direct plant-frame ray-plane intersection):
//   w = R u,  x = c + s w,  s = (h - c_z) / w_z   (z of x equals the marker height h)
// so x_xy = c_xy + (h - c_z) w_xy / w_z. Its 2x2 covariance
//   Sigma_xy = J_pose Sigma_pose J_pose^T + J_u diag(sigma_pan_eff^2, sigma_tilt^2) J_u^T
// with J_pose = d x_xy / d[delta_theta, delta_c] for the LEFT rotation
// perturbation R = Exp(delta_theta) R_hat of adjusted_resection.h, and J_u the
// derivative along the bearing's tangent directions (e_pan, e_tilt; see
// TangentOfBearing). Marker yaw: gamma_m measured by the caller; a flat
// marker's yaw changes by delta_theta_z under a camera rotation error, so
//   Sigma(x, y, gamma_m) = J3 Sigma_pose J3^T + (bearing and yaw-measurement terms),
// which keeps the correlation of position and yaw through the camera pose.
// Facility (Eq. 20-22 of Hermann et al. 2023, P_xi_F = P_xi_M * (F_xi_M)^-1):
//   gamma_f = gamma_m - gamma_fm,  p_f = p_m - Rz(gamma_f) t_fm,
// with the mounting (t_fm, gamma_fm) uncertain by sigma_position per axis and
// sigma_yaw; the offset t_fm rotates with the yaw, so a yaw error moves p_f by
// |t_fm| sigma_yaw. First order throughout; validated against Monte Carlo in
// facility_uncertainty_test.cc to 10 %.
// Preconditions (typed errors): finite inputs, unit bearing, sigmas >= 0, a
// symmetric positive semi-definite pose covariance, a ray that meets the plane
// z = h in front of the camera (not parallel to it).
#pragma once

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/planar_pose.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

struct CameraPoseWithCovariance {
  Rigid3d plant_from_camera;
  // [delta_theta (left, plant frame), delta_c]; radians and metres.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

struct MarkerSighting {
  Eigen::Vector3d bearing_in_camera = Eigen::Vector3d::UnitZ();  // unit u
  double sigma_pan = 0.0;            // radians
  double sigma_tilt = 0.0;           // radians
  double marker_height = 0.0;        // h: the marker's z in the plant, metres
  double marker_yaw_in_plant = 0.0;  // gamma_m as measured, radians
  double sigma_marker_yaw = 0.0;     // the yaw measurement's own sigma (homography), radians
};

struct MarkerMounting {
  PlanarPose facility_from_marker;  // nominal (the paper's F_xi_M)
  double sigma_position = 0.002;    // metres per axis (x, y of t_fm)
  double sigma_yaw = 0.0034906585;  // radians (0.2 deg)
};

struct PlanarEstimate {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // z = the given height
  double yaw = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, yaw)
  double sigma_z = 0.0;  // σ of position.z where it was measured (geometry/ranged_mark.h), else 0
  double SigmaX() const;
  double SigmaY() const;
  double SigmaYaw() const;
  // sqrt(sigma_x^2 + sigma_y^2): the RMS of the radial XY error.
  double SigmaRadial() const;
};

Result<PlanarEstimate> MarkerPoseWithCovariance(const CameraPoseWithCovariance& camera, const MarkerSighting& sighting);

struct FacilityEstimate {
  PlanarEstimate marker;
  PlanarEstimate facility;  // plant_from_facility with its (x, y, yaw) covariance
};

Result<FacilityEstimate> FacilityPoseWithCovariance(const CameraPoseWithCovariance& camera,
                                                    const MarkerSighting& sighting, const MarkerMounting& mounting);
// The mounting step alone (Eq. 20-22 with the mounting σ), from a marker estimate
// made any way (geometry/ranged_mark.h): the second half of the function above.
Result<FacilityEstimate> FacilityFromMarkerEstimate(const PlanarEstimate& marker, const MarkerMounting& mounting);

}  // namespace plantshadow
