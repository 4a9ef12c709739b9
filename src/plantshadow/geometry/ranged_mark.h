// A measure mark's 3D position from its bearing, its range along the ray (the
// tag's image size) and a prior on its height, with the full covariance.
//
// Range from the quad (RangeFromQuad). The tag is a square of edge e on a plane
// of known normal n (in C). Its corners, seen along the unit corner bearings
// u_i, lie on the plane through r u_c (u_c the centre's bearing) at
//   x_i(r) = r (n . u_c) / (n . u_i) u_i,
// so every length on the tag scales with r: r = e / s_1, s_1 the square's edge
// at r = 1, measured ACROSS the view: with a = unit(n x u_c),
//   s_1 = sqrt(sum_i (a . (x_i(1) - mean))²)
// (for a square of edge s at any in-plane rotation the sum is s²). A tag tilted
// off its assumed plane by δ changes this to second order only; the extent along
// the view changes by δ tan(viewing angle) (1.5 % at 0.5 deg and 60 deg).
// Relative σ of r from corner noise σ_px at focal length f: σ_px / (f s_1).
// `shape_residual`: the RMS of the 4 edges and 2 diagonals / sqrt 2 about their
// mean, relative: a square gives ~σ_px / e_px plus the tilt's distortion, a
// corner far off or a tag partly hidden far more.
//
// Position (MarkFromRangeAndPrior). Unknown x in P. With w = R u (the bearing in
// P), x = c + r w, and two measurements of r:
//   the range      r_m ± σ_r                                (optional)
//   the prior      z = z_p ± σ_p   ->  r = (z_p - c_z) / w_z ± σ_p / |w_z|
// the least-squares r is their information-weighted mean (the bearing is
// exact to first order along the ray: its σ moves x across it). Covariance of
// (x, y, z) and of the planar (x, y, yaw): first order in the camera pose
// (6x6, left perturbation [delta_theta, delta_c] as in facility_uncertainty.h),
// the bearing's two tangent σ, σ_r and σ_p, by central differences of the
// estimate itself; the yaw follows the camera's rotation about plant z and
// carries its own measurement σ. Without a range and with σ_p = 0 this is the
// ray cut with z = z_p of facility_uncertainty.h (the tests hold the two equal).
// Errors (typed): non-finite input, a non-unit bearing, negative σ, a ray
// parallel to the horizontal without a range, a mark behind the camera, a
// quad whose corner rays miss the tag's plane.
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/facility_uncertainty.h"

namespace plantshadow {

struct TagRange {
  double range = 0.0;           // metres, camera centre to the tag centre
  double relative_sigma = 0.0;  // σ_r / r from the corner noise alone
  double shape_residual = 0.0;  // RMS of the quad's lengths about a square, relative
};

Result<TagRange> RangeFromQuad(const std::array<Eigen::Vector3d, 4>& corner_bearings_in_camera,
                               const Eigen::Vector3d& centre_bearing_in_camera, const Eigen::Vector3d& normal_in_camera,
                               double quad_edge, double focal_px, double pixel_sigma);

struct RangedMarkInput {
  Eigen::Vector3d bearing_in_camera = Eigen::Vector3d::UnitZ();  // unit
  double sigma_pan = 0.0;
  double sigma_tilt = 0.0;
  std::optional<double> range;  // metres
  double sigma_range = 0.0;
  double prior_height = 0.0;    // z_p, metres
  std::optional<double> sigma_prior_height;  // σ_p; nullopt: no prior (the range alone)
  double marker_yaw_in_plant = 0.0;
  double sigma_marker_yaw = 0.0;
};

struct RangedMarkEstimate {
  PlanarEstimate planar;  // position (z the estimate), yaw, (x, y, yaw) covariance
  Eigen::Matrix3d covariance_xyz = Eigen::Matrix3d::Zero();
  double SigmaZ() const;
};

Result<RangedMarkEstimate> MarkFromRangeAndPrior(const CameraPoseWithCovariance& camera, const RangedMarkInput& input);

}  // namespace plantshadow
