// Rigid3d: x_in_a = a_from_b * x_in_b = R * x_in_b + t.
//
// A value type with free functions, frames in the names: a chain reads right to
// left, `plant_from_camera * camera_from_view`. Rotation is a unit quaternion.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace plantshadow {

struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& r, const Eigen::Vector3d& t) : rotation(r.normalized()), translation(t) {}
  Rigid3d(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) : rotation(Eigen::Quaterniond(r).normalized()), translation(t) {}

  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  Eigen::Matrix<double, 3, 4> ToMatrix() const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return rotation * x + translation; }
};

// b_from_a = a_from_b^-1
Rigid3d Inverse(const Rigid3d& a_from_b);
// a_from_c = a_from_b * b_from_c
Rigid3d operator*(const Rigid3d& a_from_b, const Rigid3d& b_from_c);

// Rotation about the z axis by `yaw` radians (counter-clockwise seen from +z).
Eigen::Matrix3d RotZ(double yaw);
Eigen::Matrix3d RotY(double angle);
Eigen::Matrix3d RotX(double angle);

// Yaw of a rotation: the angle of its x axis in the xy plane, atan2(R10, R00).
double YawOf(const Eigen::Matrix3d& r);

// The angle of the rotation that takes `a` to `b` (of a^T b), in [0, pi]: how far
// apart two orientations are, whatever the axis.
double RotationAngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace plantshadow
