// P3P on bearing vectors: all rigid world_from_camera with
//   x_i = world_from_camera * (lambda_i * f_i),  lambda_i > 0,  i = 1..3,
// for three unit bearings f_i in the camera frame and three world points x_i.
//
// Grunert's solution (J. A. Grunert, "Das Pothenotische Problem in erweiterter
// Gestalt", Archiv der Mathematik und Physik 1, 1841) in the form reviewed by
// R. M. Haralick, C. Lee, K. Ottenberg, M. Noelle, "Review and analysis of
// solutions of the three point perspective pose estimation problem", IJCV 13(3),
// 1994, section 2.1: with the law of cosines
//   a^2 = s2^2 + s3^2 - 2 s2 s3 cos(alpha),  b^2 = s1^2 + s3^2 - 2 s1 s3 cos(beta),
//   c^2 = s1^2 + s2^2 - 2 s1 s2 cos(gamma),
// (a = |x2 - x3|, b = |x1 - x3|, c = |x1 - x2|; cos alpha = f2.f3, ...) and
// s2 = u s1, s3 = v s1, a quartic A4 v^4 + ... + A0 = 0 is solved (companion
// matrix eigenvalues), u follows linearly, s1 from b. Each real root is polished
// by Newton's method on the three distance equations, and the pose follows from
// the three camera-frame points s_i f_i by a rigid Umeyama alignment.
// Up to four solutions; none if the points are collinear or the bearings
// coincide. Solutions whose distance equations do not hold to 1e-8 (relative)
// after polishing are dropped.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

// bearings_in_camera: unit vectors (PS_CHECKed to |f| = 1 within 1e-9).
std::vector<Rigid3d> SolveP3P(const std::array<Eigen::Vector3d, 3>& bearings_in_camera,
                              const std::array<Eigen::Vector3d, 3>& points_in_world);

}  // namespace plantshadow
