#include "plantshadow/geometry/line_box.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(LineBoxInterval, GivesTheEntryAndExitOrAMiss) {
  const Eigen::Vector3d lo(0, 0, 0), hi(2, 1, 1);
  double t0 = 0, t1 = 0;
  // Along x through the middle: in at x = 0, out at x = 2.
  ASSERT_TRUE(LineBoxInterval({-1, 0.5, 0.5}, {1, 0, 0}, lo, hi, &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 1.0);
  EXPECT_DOUBLE_EQ(t1, 3.0);
  // The reverse direction swaps the slabs.
  ASSERT_TRUE(LineBoxInterval({3, 0.5, 0.5}, {-2, 0, 0}, lo, hi, &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 0.5);
  EXPECT_DOUBLE_EQ(t1, 1.5);
  // Parallel to y, outside the box in z: a miss; inside in z: a hit.
  EXPECT_FALSE(LineBoxInterval({1, -1, 1.5}, {0, 1, 0}, lo, hi, &t0, &t1));
  ASSERT_TRUE(LineBoxInterval({1, -1, 0.5}, {0, 1, 0}, lo, hi, &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 1.0);
  EXPECT_DOUBLE_EQ(t1, 2.0);
  // A line that passes beside the box.
  EXPECT_FALSE(LineBoxInterval({3, 2, 0.5}, {1, -1, 0}, lo, hi, &t0, &t1));  // y in [0, 1] only where x > 2
}

}  // namespace
}  // namespace plantshadow
