// Measure-mark position: the bearing ray from the camera meets the horizontal
// plane z = h of the mark (paper section 3.5, Eq. 7-12), in two equivalent forms.
//
// (a) The paper's form, in the camera frame C:
//   P_VL_i = (x_i, y_i, 0) virtual landmarks on the floor; C_VL_i = (1/m) R^T (P_VL_i - Delta)   (Eq. 7)
//   B_base: n_B . (p - r_B) = 0, r_B = centroid of C_VL_i, n_B the unit normal of
//           their best-fit plane, oriented away from the camera (n_B . r_B > 0, i.e.
//           toward the floor)                                                   (Eq. 8)
//   a_i    = the mark's unit bearing in C                                      (Eq. 9)
//   B_i:   n_B . (p - (r_B - n_B z_pm / m)) = 0                                (Eq. 10)
//   C_M_i  = [n_B . (r_B - n_B z_pm / m)] / (n_B . a_i) * a_i                  (Eq. 11)
//   P_M_i  = Delta + m R C_M_i                                                 (Eq. 12)
//   The paper shifts by z_pm; we shift by z_pm / m, the plant height expressed
//   in C's units (m = 1 without error, so the two agree there). With this the
//   plane lies exactly at plant height z_pm for any m.
// (b) Directly in the plant frame P:
//   x = c + s d,  c = Delta,  d = R a_i (unit),  s = (h - c_z) / d_z > 0.
// Both agree to rounding for any Sim3d (tests hold this), (b) is the simpler one.
//
// Errors (kDegenerate): a ray parallel to the plane (|d_z| or |n_B . a| below
// `parallel_tolerance`), a ray that meets the plane behind the camera (pointing
// away), fewer than 3 landmarks or landmarks collinear in x, y (the virtual
// landmarks span no plane); kInvalidArgument for non-finite input.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/helmert.h"

namespace plantshadow {

struct PlaneIntersectionOptions {
  double parallel_tolerance = 1e-9;  // |cos| of the angle between ray and plane normal

  Status Check() const;
};

struct MarkPosition {
  Eigen::Vector3d x_in_plant = Eigen::Vector3d::Zero();   // P_M_i, metres
  Eigen::Vector3d x_in_camera = Eigen::Vector3d::Zero();  // C_M_i, camera units
  double ray_length = 0.0;                                // |C_M_i|, camera units
};

// Eq. 7-8: the floor plane seen from the camera.
struct BasePlane {
  Eigen::Vector3d normal_in_camera = Eigen::Vector3d::UnitZ();  // n_B, unit, toward the floor
  Eigen::Vector3d point_in_camera = Eigen::Vector3d::Zero();    // r_B
};

// `landmarks_in_plant` are the surveyed landmark positions (their z is replaced by 0).
Result<BasePlane> BasePlaneFromLandmarks(const Sim3d& plant_from_camera,
                                         const std::vector<Eigen::Vector3d>& landmarks_in_plant);

// Eq. 9-12. `mark_height` is z_pm, metres above the floor z = 0; `what` names
// the mark in messages.
Result<MarkPosition> IntersectPaper(const Sim3d& plant_from_camera, const BasePlane& base,
                                    const Eigen::Vector3d& bearing_in_camera, double mark_height,
                                    const std::string& what = "mark", const PlaneIntersectionOptions& options = {});

// Form (b): the plane z = mark_height in P.
Result<MarkPosition> IntersectHorizontalPlane(const Sim3d& plant_from_camera, const Eigen::Vector3d& bearing_in_camera,
                                              double mark_height, const std::string& what = "mark",
                                              const PlaneIntersectionOptions& options = {});

}  // namespace plantshadow
