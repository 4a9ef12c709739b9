#include "plantshadow/camera/vapix/vapix_protocol.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(VapixProtocol, MovePathInDegreesWithSpeedAndZoomSteps) {
  EXPECT_EQ(VapixMovePath(PtzPosition{12.5 * kDeg, -45.25 * kDeg, 1234.4}, 0.5),
            "/axis-cgi/com/ptz.cgi?pan=12.5000&tilt=-45.2500&zoom=1234&speed=50");
  // VAPIX takes pan -180..180: an endless-pan target beyond is wrapped, not sent as 190 or 359.
  EXPECT_EQ(VapixMovePath(PtzPosition{190.0 * kDeg, -10.0 * kDeg, 1}, 1.0),
            "/axis-cgi/com/ptz.cgi?pan=-170.0000&tilt=-10.0000&zoom=1&speed=100");
  EXPECT_EQ(VapixMovePath(PtzPosition{359.0 * kDeg, -10.0 * kDeg, 1}, 1.0),
            "/axis-cgi/com/ptz.cgi?pan=-1.0000&tilt=-10.0000&zoom=1&speed=100");
  EXPECT_EQ(VapixSpeed(0.001), 1);
  EXPECT_EQ(VapixSpeed(1.0), 100);
  EXPECT_EQ(VapixSpeed(0.014), 1);
  EXPECT_EQ(VapixSpeed(0.016), 2);
}

TEST(VapixProtocol, ParsesPositionInAnyOrderWithCrLf) {
  auto p = ParseVapixPosition("zoom=4000\r\niris=5000\r\npan=-170.25\r\ntilt=-30.5\r\n");
  ASSERT_TRUE(p.ok()) << p.error().ToString();
  EXPECT_NEAR(p->pan, -170.25 * kDeg, 1e-12);
  EXPECT_NEAR(p->tilt, -30.5 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(p->zoom, 4000);
}

TEST(VapixProtocol, PositionErrorsAreTypedAndNameTheField) {
  auto missing = ParseVapixPosition("pan=1\ntilt=2\n");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kProtocol);
  EXPECT_NE(missing.error().message.find("zoom="), std::string::npos);
  auto bad = ParseVapixPosition("pan=abc\ntilt=2\nzoom=1\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("pan=abc"), std::string::npos);
  auto refused = ParseVapixPosition("Error: camera 1 not available\n");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kCamera);
  EXPECT_NE(refused.error().message.find("camera 1 not available"), std::string::npos);
  EXPECT_EQ(ParseVapixPosition("garbage line\n").error().code, ErrorCode::kProtocol);
  // Finite but absurd (issue 17: nothing absurd believed).
  auto absurd = ParseVapixPosition("pan=1e30\ntilt=-30\nzoom=1\n");
  ASSERT_FALSE(absurd.ok());
  EXPECT_EQ(absurd.error().code, ErrorCode::kProtocol);
  EXPECT_NE(absurd.error().message.find("pan=1e30 tilt=-30 zoom=1 is no camera position"), std::string::npos)
      << absurd.error().message;
  EXPECT_FALSE(ParseVapixPosition("pan=10\ntilt=-200\nzoom=1\n").ok());
  EXPECT_TRUE(ParseVapixPosition("pan=180\ntilt=-90\nzoom=9999\n").ok());
}

TEST(VapixProtocol, ParsesLimitsAndEndlessPan) {
  auto limits = ParseVapixLimits(
      "MinPan=-180\nMaxPan=180\nMinTilt=-90\nMaxTilt=0\nMinZoom=1\nMaxZoom=9999\nMinFieldAngle=22\n");
  ASSERT_TRUE(limits.ok()) << limits.error().ToString();
  EXPECT_TRUE(limits->endless_pan);
  EXPECT_NEAR(limits->min_tilt, -std::numbers::pi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(limits->max_zoom, 9999);
  auto narrow = ParseVapixLimits("MinPan=-170\nMaxPan=170\nMinTilt=-90\nMaxTilt=20\nMinZoom=1\nMaxZoom=9999\n");
  ASSERT_TRUE(narrow.ok());
  EXPECT_FALSE(narrow->endless_pan);
  EXPECT_EQ(ParseVapixLimits("MinPan=10\nMaxPan=0\nMinTilt=-90\nMaxTilt=0\nMinZoom=1\nMaxZoom=2\n").error().code,
            ErrorCode::kProtocol);
}

}  // namespace
}  // namespace plantshadow
