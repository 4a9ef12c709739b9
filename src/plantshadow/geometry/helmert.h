// Helmert (7-parameter similarity) transformation, the paper's Eq. 6:
//   x_in_a = a_from_b * x_in_b = translation + scale * R * x_in_b,
//   R = Rz(gamma) * Ry(beta) * Rx(alpha).
//
// Sim3d is the value type (unit quaternion rotation, scale > 0). EstimateHelmert
// is the paper's estimator: a numerical least-squares solve of
//   min over (Delta, m, R)  sum_i || x_in_target_i - (Delta + m R x_in_source_i) ||^2
// from >= 3 non-collinear point pairs (section 3.4: "resolved using a numerical
// least-square solver"). What we do:
//   * initial values from the three pairs that span the largest triangle in the
//     source: R0 maps the orthonormal triad of that triangle (e1 along one edge,
//     e3 its normal, e2 = e3 x e1) in the source onto the same triad in the
//     target; m0 = ratio of RMS distances from the centroids; Delta0 from the
//     centroids. Exact for noise-free data, close for noisy data.
//   * Ceres (Levenberg-Marquardt, automatic derivatives) over 7 parameters:
//     Delta (3), m (1) and a rotation increment w (3, angle-axis) with
//     R = Exp(w) * R0. The increment is the 3-parameter rotation of Eq. 6 without
//     the gimbal lock of the Euler angles at beta = +-90 deg; the Euler angles
//     alpha, beta, gamma of Eq. 6 are then read off R (HelmertAnglesFromRotation).
// The solution is the least-squares optimum (tests hold its first-order
// conditions), i.e. the same as the closed form of Umeyama 1991.
//
// The geodetic small-angle "position vector" form (EPSG method 1033 / 9606, IOGP
// Guidance Note 7-2 section 4.4.3) is PositionVectorTransform:
//   X_t = T + (1 + dS) * [[1, -rZ, rY], [rZ, 1, -rX], [-rY, rX, 1]] * X_s.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

struct Sim3d {
  double scale = 1.0;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Sim3d() = default;
  Sim3d(double s, const Eigen::Quaterniond& r, const Eigen::Vector3d& t)
      : scale(s), rotation(r.normalized()), translation(t) {}
  Sim3d(double s, const Eigen::Matrix3d& r, const Eigen::Vector3d& t)
      : scale(s), rotation(Eigen::Quaterniond(r).normalized()), translation(t) {}

  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return scale * (rotation * x) + translation; }
  // The rigid part (scale dropped): same rotation and translation.
  Rigid3d ToRigid() const { return Rigid3d(rotation, translation); }
};

// b_from_a = a_from_b^-1: x_b = (1/m) R^T (x_a - t)
Sim3d Inverse(const Sim3d& a_from_b);
// a_from_c = a_from_b * b_from_c
Sim3d operator*(const Sim3d& a_from_b, const Sim3d& b_from_c);

// Eq. 6 rotation Rz(gamma) Ry(beta) Rx(alpha) and its inverse; angles in
// radians, beta in [-pi/2, pi/2] (at beta = +-pi/2 alpha is set to 0).
Eigen::Matrix3d RotationFromHelmertAngles(const Eigen::Vector3d& alpha_beta_gamma);
Eigen::Vector3d HelmertAnglesFromRotation(const Eigen::Matrix3d& r);

struct HelmertPointPair {
  std::string id;  // names the point in error messages (a landmark id); may be empty
  Eigen::Vector3d x_in_source = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_in_target = Eigen::Vector3d::Zero();
};

struct HelmertOptions {
  int max_iterations = 100;
  double function_tolerance = 1e-16;
  double parameter_tolerance = 1e-14;
  // Points are collinear when the second singular value of the centred point
  // cloud is below this fraction of the first.
  double collinearity_tolerance = 1e-9;

  Status Check() const;
};

struct HelmertFit {
  Sim3d target_from_source;
  Eigen::Vector3d alpha_beta_gamma = Eigen::Vector3d::Zero();  // Eq. 6 angles of the rotation
  std::vector<Eigen::Vector3d> residuals;  // x_in_target - target_from_source * x_in_source, per pair
  double rms = 0.0;                        // sqrt(mean squared residual norm), target units
  int iterations = 0;
  bool converged = false;
};

// Errors: fewer than 3 pairs (kDegenerate), a non-finite coordinate
// (kInvalidArgument, names the point), coincident or collinear points in the
// source or target (kDegenerate, names the points).
Result<HelmertFit> EstimateHelmert(const std::vector<HelmertPointPair>& pairs, const HelmertOptions& options = {});

// EPSG 1033 / 9606 position-vector transformation with small rotations.
struct PositionVectorTransform {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // tX, tY, tZ, metres
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     // rX, rY, rZ, radians (position-vector sign)
  double scale_ppm = 0.0;                                 // dS, parts per million

  Eigen::Vector3d operator*(const Eigen::Vector3d& x_source) const;
  // The exact similarity whose rotation is Exp(rotation) (agrees to O(r^2)).
  Sim3d ToSim3() const;
};

}  // namespace plantshadow
