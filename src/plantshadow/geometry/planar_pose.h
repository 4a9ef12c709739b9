// PlanarPose: a pose on the floor, x_in_a = a_from_b * x_in_b = Rz(yaw) * x_in_b + p.
//
// Facilities stand on the floor and measure marks lie flat on them, so their
// poses are a position and a yaw about the plant's z axis (the paper's
// xi = (x, y, z, gamma), Eq. 20-22). Composition and inverse are exact.
#pragma once

#include <Eigen/Core>

#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

struct PlanarPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;  // radians, counter-clockwise about +z

  Rigid3d ToRigid() const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const;
};

// b_from_a = a_from_b^-1
PlanarPose Inverse(const PlanarPose& a_from_b);
// a_from_c = a_from_b * b_from_c (yaw wrapped to (-pi, pi])
PlanarPose operator*(const PlanarPose& a_from_b, const PlanarPose& b_from_c);

}  // namespace plantshadow
