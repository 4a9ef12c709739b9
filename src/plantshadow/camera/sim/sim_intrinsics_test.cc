#include "plantshadow/camera/sim/sim_intrinsics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

TEST(SimIntrinsicsTest, FieldOfViewAtTheEndsAndLinearBetween) {
  const ImagingModel imaging;
  EXPECT_NEAR(RadToDeg(SimHorizontalFovAtZoom(imaging, 1.0)), 59.2, 1e-9);
  EXPECT_NEAR(RadToDeg(SimHorizontalFovAtZoom(imaging, 9999.0)), 6.0, 1e-9);
  const Intrinsics wide = SimIntrinsicsAtZoom(imaging, 1.0);
  const Intrinsics mid = SimIntrinsicsAtZoom(imaging, 5000.0);
  const Intrinsics tele = SimIntrinsicsAtZoom(imaging, 9999.0);
  EXPECT_NEAR(mid.fx, wide.fx + (tele.fx - wide.fx) * 4999.0 / 9998.0, 1e-6 * mid.fx);
  // The paper's rough-scan zoom, 2222 steps: 3.19x, 20.2 deg wide.
  EXPECT_NEAR(RadToDeg(SimHorizontalFovAtZoom(imaging, 2222.0)), 20.22, 0.01);
  EXPECT_NEAR(wide.fx, 960.0 / std::tan(DegToRad(29.6)), 1e-9);
  EXPECT_EQ(wide.cx, 959.5);
  EXPECT_EQ(wide.cy, 539.5);
  EXPECT_EQ(wide.fx, wide.fy);
  EXPECT_EQ(wide.k1, 0.0);
  EXPECT_EQ(wide.width, 1920);
  EXPECT_EQ(wide.height, 1080);
}

}  // namespace
}  // namespace plantshadow
