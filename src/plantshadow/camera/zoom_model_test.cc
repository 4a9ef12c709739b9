#include "plantshadow/camera/zoom_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

TEST(ZoomModel, FieldOfViewEndsAndMagnificationLinearInTheStep) {
  const ZoomModel m = ZoomModel::AxisM5525E();
  const Intrinsics wide = m.IntrinsicsAt(1);
  const Intrinsics tele = m.IntrinsicsAt(9999);
  EXPECT_NEAR(2 * std::atan(960.0 / wide.fx), DegToRad(59.2), 1e-12);
  EXPECT_NEAR(2 * std::atan(960.0 / tele.fx), DegToRad(6.0), 1e-12);
  EXPECT_NEAR(m.IntrinsicsAt(5000).fx, 0.5 * (wide.fx + tele.fx), 1e-6 * tele.fx);
  // Magnification linear in the step: 3x a third of the way from 1x to the tele end's 10.84x.
  EXPECT_NEAR(m.IntrinsicsAt(1 + 9998.0 * 2 / (tele.fx / wide.fx - 1)).fx, 3 * wide.fx, 1e-9 * wide.fx);
  EXPECT_DOUBLE_EQ(wide.cx, 959.5);
  EXPECT_DOUBLE_EQ(wide.cy, 539.5);
  EXPECT_EQ(m.IntrinsicsAt(-5).fx, wide.fx);  // clamped
}

TEST(ZoomModel, InverseRoundTrip) {
  const ZoomModel m = ZoomModel::AxisM5525E();
  for (double z : {1.0, 2222.0, 5000.5, 9999.0}) EXPECT_NEAR(m.ZoomForFocalLength(m.IntrinsicsAt(z).fx), z, 1e-6);
  EXPECT_EQ(m.ZoomForFocalLength(1.0), 1.0);
  EXPECT_EQ(m.ZoomForFocalLength(1e9), 9999.0);
}

TEST(ZoomModel, TableInterpolatesAndValidates) {
  auto row = [](double zoom, double f, double cx) {
    return ZoomRow{zoom, Intrinsics{f, f, cx, 539.5, -0.01, 0.0, 1920, 1080}};
  };
  auto m = ZoomModel::FromTable({row(1, 1000, 950), row(5000, 4000, 960), row(9999, 16000, 970)});
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_NEAR(m->IntrinsicsAt(2500.5).fx, 2500.0, 1e-9);
  EXPECT_NEAR(m->IntrinsicsAt(2500.5).cx, 955.0, 1e-9);
  EXPECT_NEAR(m->ZoomForFocalLength(10000.0), 7499.5, 1e-9);
  EXPECT_FALSE(ZoomModel::FromTable({row(1, 1000, 950)}).ok());
  auto bad = ZoomModel::FromTable({row(1, 1000, 950), row(2, 900, 950)});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("row 2"), std::string::npos);
  EXPECT_FALSE(ZoomModel::FromFieldOfView(1920, 1080, DegToRad(6), DegToRad(60)).ok());
}

}  // namespace
}  // namespace plantshadow
