#include "plantshadow/geometry/rigid3.h"

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

Rigid3d RandomRigid(int seed) {
  std::srand(static_cast<unsigned>(seed));
  return Rigid3d(Eigen::Quaterniond::UnitRandom(), Eigen::Vector3d::Random() * 10.0);
}

TEST(Rigid3d, InverseAndCompositionAreConsistent) {
  for (int seed = 0; seed < 20; ++seed) {
    const Rigid3d a_from_b = RandomRigid(seed);
    const Rigid3d b_from_c = RandomRigid(seed + 100);
    const Eigen::Vector3d x_in_c = Eigen::Vector3d::Random();
    const Eigen::Vector3d chained = a_from_b * (b_from_c * x_in_c);
    EXPECT_LT(((a_from_b * b_from_c) * x_in_c - chained).norm(), 1e-12);
    EXPECT_LT((Inverse(a_from_b) * (a_from_b * x_in_c) - x_in_c).norm(), 1e-12);
  }
}

TEST(Rigid3d, YawOfRotZ) {
  EXPECT_NEAR(YawOf(RotZ(0.3)), 0.3, 1e-15);
  EXPECT_NEAR(YawOf(RotZ(-2.9)), -2.9, 1e-15);
  // A rotation about x (a camera looking down) keeps the x axis and its yaw.
  EXPECT_NEAR(YawOf(RotZ(1.1) * RotX(3.14159)), 1.1, 1e-12);
}

TEST(Rigid3d, RotationAngleBetweenIsTheAngleOfTheRelativeRotation) {
  const Eigen::Matrix3d a = RotZ(0.4) * RotX(2.0);
  EXPECT_NEAR(RotationAngleBetween(a, a), 0.0, 1e-7);
  EXPECT_NEAR(RotationAngleBetween(a, a * RotY(0.25)), 0.25, 1e-12);
  EXPECT_NEAR(RotationAngleBetween(a * RotY(0.25), a), 0.25, 1e-12);
  EXPECT_NEAR(RotationAngleBetween(RotZ(0.1), RotZ(-3.0)), 3.1, 1e-12);  // the far way round is 2 pi - 3.1
  EXPECT_NEAR(RotationAngleBetween(RotZ(1.0), RotZ(1.0) * RotX(kPi)), kPi, 1e-9);
}

}  // namespace
}  // namespace plantshadow
