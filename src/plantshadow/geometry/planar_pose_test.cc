#include "plantshadow/geometry/planar_pose.h"

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

TEST(PlanarPose, AgreesWithRigid3d) {
  const PlanarPose a_from_b{{1.0, -2.0, 0.5}, DegToRad(170.0)};
  const PlanarPose b_from_c{{0.3, 0.4, 0.9}, DegToRad(35.0)};
  const Eigen::Vector3d x{0.1, 0.2, 0.3};
  EXPECT_LT(((a_from_b * b_from_c) * x - (a_from_b.ToRigid() * b_from_c.ToRigid()) * x).norm(), 1e-12);
  EXPECT_NEAR((a_from_b * b_from_c).yaw, DegToRad(-155.0), 1e-12);
  const PlanarPose identity = a_from_b * Inverse(a_from_b);
  EXPECT_LT(identity.position.norm(), 1e-12);
  EXPECT_NEAR(identity.yaw, 0.0, 1e-12);
}

}  // namespace
}  // namespace plantshadow
