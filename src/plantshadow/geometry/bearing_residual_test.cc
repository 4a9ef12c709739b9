#include "plantshadow/geometry/bearing_residual.h"

#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace plantshadow {
namespace {

// The templated residual at omega = 0 is EvaluateBearingResidual's, and at a
// small omega it is the residual at the rotation Exp(omega) R0.
TEST(NormalisedBearingResidual, AgreesWithTheAnalyticResidualAtAnyLeftPerturbation) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d r0 =
        Eigen::AngleAxisd(n01(rng), Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized()).toRotationMatrix();
    const Eigen::Vector3d c(n01(rng), n01(rng), 8.0 + n01(rng));
    const Eigen::Vector3d x(5 * n01(rng), 5 * n01(rng), n01(rng));
    // The measured bearing: the true one turned by ~1 mrad.
    const Eigen::Vector3d u = (Eigen::AngleAxisd(1e-3, Eigen::Vector3d::UnitX()) * (r0.transpose() * (x - c))).normalized();
    const BearingTangent tangent = TangentOfBearing(u, 2e-4, 3e-4);
    const double zero[3] = {0.0, 0.0, 0.0};
    double r[2];
    NormalisedBearingResidual(r0, tangent, zero, c.data(), x.data(), r);
    const Eigen::Vector2d expected = EvaluateBearingResidual(r0, c, x, tangent).residual;
    EXPECT_NEAR(r[0], expected(0), 1e-9 * (1 + expected.norm()));
    EXPECT_NEAR(r[1], expected(1), 1e-9 * (1 + expected.norm()));
    const Eigen::Vector3d omega(1e-3 * n01(rng), 1e-3 * n01(rng), 1e-3 * n01(rng));
    NormalisedBearingResidual(r0, tangent, omega.data(), c.data(), x.data(), r);
    const Eigen::Matrix3d turned = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix() * r0;
    const Eigen::Vector2d at_turned = EvaluateBearingResidual(turned, c, x, tangent).residual;
    EXPECT_NEAR(r[0], at_turned(0), 1e-9 * (1 + at_turned.norm()));
    EXPECT_NEAR(r[1], at_turned(1), 1e-9 * (1 + at_turned.norm()));
  }
}

}  // namespace
}  // namespace plantshadow
