// Yaw of a face-up measure mark from its four corner bearings, using what is
// known: the mark lies flat (its +z along the plant's +z) at height h, and the
// camera pose is solved.
//
//   p_i = c + s_i R u_i,  s_i = (h - c_z) / (R u_i)_z      (each corner ray cut with z = h)
//   yaw = argmin_yaw sum_i | (p_i - p̄) - Rz(yaw) (q_i - q̄) |²
//       = atan2( sum_i (q_i - q̄) × (p_i - p̄),  sum_i (q_i - q̄) · (p_i - p̄) )   (2D Procrustes)
// with q_i the ideal corners in the tag frame (ApriltagCornersInTag, libapriltag's order).
//
// Why: the homography decomposition (tag_yaw.h) must also find the tag's tilt,
// which for a 60 mm quad at several metres is barely observable, and a wrong
// tilt turns the in-plane angle by degrees; this form has no tilt to find and
// is exact wherever the tag is in the image. Errors: a corner ray that does not
// reach the plane in front of the camera.
#pragma once

#include <array>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

Result<double> FlatMarkerYaw(const std::array<Eigen::Vector3d, 4>& corner_bearings_in_camera,
                             const Rigid3d& plant_from_camera, double height, double quad_edge);

}  // namespace plantshadow
