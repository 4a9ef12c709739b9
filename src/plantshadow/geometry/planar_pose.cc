#include "plantshadow/geometry/planar_pose.h"

#include "plantshadow/core/units.h"

namespace plantshadow {

Rigid3d PlanarPose::ToRigid() const { return Rigid3d(RotZ(yaw), position); }

Eigen::Vector3d PlanarPose::operator*(const Eigen::Vector3d& x) const { return RotZ(yaw) * x + position; }

PlanarPose Inverse(const PlanarPose& a_from_b) {
  PlanarPose b_from_a;
  b_from_a.yaw = WrapAngle(-a_from_b.yaw);
  b_from_a.position = -(RotZ(-a_from_b.yaw) * a_from_b.position);
  return b_from_a;
}

PlanarPose operator*(const PlanarPose& a_from_b, const PlanarPose& b_from_c) {
  PlanarPose a_from_c;
  a_from_c.yaw = WrapAngle(a_from_b.yaw + b_from_c.yaw);
  a_from_c.position = a_from_b * b_from_c.position;
  return a_from_c;
}

}  // namespace plantshadow
