// NormalisedBearingResidual: the 2-vector angular residual W E^T b of one bearing
// sighting, templated for Ceres' automatic differentiation (the model is
// adjusted_resection.h's):
//   b = the unit direction of R^T (X - c), R = Exp(omega) R0 (omega a left
//       perturbation of the linearisation point R0), c the camera centre, X the point;
//   E = tangent.basis, W = 1 / tangent.sigma per column.
// At omega = 0 it is EvaluateBearingResidual's residual (bearing_residual_test.cc).
// The adjusted resection's Ceres path and the joint solver both use it.
#pragma once

#include <ceres/jet.h>
#include <ceres/rotation.h>

#include <Eigen/Core>

#include "plantshadow/geometry/adjusted_resection.h"

namespace plantshadow {

template <typename T>
void NormalisedBearingResidual(const Eigen::Matrix3d& rotation0, const BearingTangent& tangent, const T* omega,
                               const T* centre, const T* x, T* residual) {
  const T d[3] = {x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]};
  const T neg[3] = {-omega[0], -omega[1], -omega[2]};
  T q[3];
  ceres::AngleAxisRotatePoint(neg, d, q);  // Exp(-omega) d
  T p[3];                                  // R0^T Exp(-omega) d = R^T d
  for (int a = 0; a < 3; ++a) p[a] = rotation0(0, a) * q[0] + rotation0(1, a) * q[1] + rotation0(2, a) * q[2];
  const T norm = ceres::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  for (int c = 0; c < 2; ++c) {
    const Eigen::Vector3d e = tangent.basis.col(c);
    residual[c] = (e.x() * p[0] + e.y() * p[1] + e.z() * p[2]) / (norm * tangent.sigma(c));
  }
}

}  // namespace plantshadow
