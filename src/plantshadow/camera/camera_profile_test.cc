#include "plantshadow/camera/camera_profile.h"

#include <cmath>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

TEST(CameraProfile, DefaultIsThePapersCalibration) {
  const CameraProfile p = DefaultCameraProfile();
  EXPECT_TRUE(p.Check().ok());
  EXPECT_DOUBLE_EQ(p.axes.tilt_slope, 0.0132);
  EXPECT_NEAR(RadToDeg(p.axes.tilt_bias), 1.241, 1e-12);
  EXPECT_NEAR(RadToDeg(p.ReadingSigma()), std::sqrt((0.02 * 0.02 + 0.01 * 0.01) / 12.0), 1e-12);
  // Approached from below, the axes lag by half the backlash.
  EXPECT_NEAR(RadToDeg(p.ApproachCorrection().pan_offset), -0.02, 1e-12);
}

TEST(CameraProfile, YamlRoundTripBothZoomForms) {
  CameraProfile p = DefaultCameraProfile();
  p.tilt_backlash = DegToRad(0.013);
  p.axes.pan_offset = DegToRad(-0.37);
  auto back = ParseCameraProfileYaml(ToCameraProfileYaml(p), "profile.yaml");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_NEAR(back->tilt_backlash, p.tilt_backlash, 1e-15);
  EXPECT_NEAR(back->axes.pan_offset, p.axes.pan_offset, 1e-15);
  EXPECT_NEAR(back->zoom.IntrinsicsAt(4321).fx, p.zoom.IntrinsicsAt(4321).fx, 1e-9);

  auto table = ZoomModel::FromTable({{1, {1500, 1500, 950, 540, -0.02, 0, 1920, 1080}},
                                     {9999, {17000, 17050, 961, 538, 0, 0, 1920, 1080}}});
  ASSERT_TRUE(table.ok());
  p.zoom = *table;
  auto back2 = ParseCameraProfileYaml(ToCameraProfileYaml(p), "profile.yaml");
  ASSERT_TRUE(back2.ok()) << back2.error().ToString();
  EXPECT_TRUE(back2->zoom.is_table());
  EXPECT_NEAR(back2->zoom.IntrinsicsAt(5000).fy, p.zoom.IntrinsicsAt(5000).fy, 1e-9);
  EXPECT_NEAR(back2->zoom.IntrinsicsAt(1).k1, -0.02, 1e-15);
}

TEST(CameraProfile, ErrorsNameFileLineAndField) {
  const std::string text =
      "model: x\n"
      "zoom: {hfov_wide_deg: 59.2, hfov_tele_deg: 6}\n"
      "backlash:\n"
      "  pan_deg: \"0.04 deg\"\n";
  auto bad = ParseCameraProfileYaml(text, "cam.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind("cam.yaml:4: backlash.pan_deg: expected a number in degrees", 0), 0u)
      << bad.error().message;
  auto unknown = ParseCameraProfileYaml("model: x\nzoom: {hfov_wide_deg: 59.2, hfov_tele_deg: 6}\nspeed: 3\n", "c.yaml");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("c.yaml:3: speed: unknown key"), std::string::npos) << unknown.error().message;
  auto missing = ParseCameraProfileYaml("model: x\n", "m.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("zoom: missing"), std::string::npos) << missing.error().message;
}

// The measured motion-start latency: kept through YAML, and what the drivers wait.
TEST(CameraProfile, MotionStartLatencyRoundTripAndTimeout) {
  CameraProfile p = DefaultCameraProfile();
  EXPECT_FALSE(p.motion_start_latency_s.has_value());
  EXPECT_EQ(ToCameraProfileYaml(p).find("motion:"), std::string::npos);
  EXPECT_DOUBLE_EQ(MotionStartTimeout(p, 2.0), 2.0);  // unmeasured: the drivers' default
  p.motion_start_latency_s = 0.62;
  p.motion_start_latency_median_s = 0.6;
  auto back = ParseCameraProfileYaml(ToCameraProfileYaml(p), "profile.yaml");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_DOUBLE_EQ(back->motion_start_latency_s.value_or(-1), 0.62);
  EXPECT_DOUBLE_EQ(back->motion_start_latency_median_s.value_or(-1), 0.6);
  EXPECT_NEAR(MotionStartTimeout(*back, 2.0), 1.49, 1e-12);
  const std::string head =
      "model: x\nzoom: {hfov_wide_deg: 59.2, hfov_tele_deg: 6}\nrepeatability: {range_at_approach_speed_deg: 0.02}\n";
  auto negative = ParseCameraProfileYaml(head + "motion: {start_latency_s: -0.1}\n", "c.yaml");
  ASSERT_FALSE(negative.ok());
  EXPECT_NE(negative.error().message.find("start_latency_s must be in [0, 30] s"), std::string::npos)
      << negative.error().message;
  auto no_max = ParseCameraProfileYaml(head + "motion: {start_latency_median_s: 0.3}\n", "c.yaml");
  ASSERT_FALSE(no_max.ok());
  EXPECT_NE(no_max.error().message.find("c.yaml:4: motion.start_latency_s: missing"), std::string::npos)
      << no_max.error().message;
}

TEST(CameraProfile, ResponseDefaultsToSrgbAndRoundTripsEveryForm) {
  EXPECT_EQ(DefaultCameraProfile().response.kind, CameraResponse::Kind::kSrgb);
  const std::string base =
      "model: x\nzoom: {hfov_wide_deg: 59.2, hfov_tele_deg: 6}\nrepeatability: {range_at_approach_speed_deg: 0.02}\n";
  auto none = ParseCameraProfileYaml(base, "p.yaml");
  ASSERT_TRUE(none.ok()) << none.error().ToString();
  EXPECT_EQ(none->response.kind, CameraResponse::Kind::kSrgb);  // a profile without the key: the default
  auto gamma = ParseCameraProfileYaml(base + "response: gamma 2.4\n", "p.yaml");
  ASSERT_TRUE(gamma.ok()) << gamma.error().ToString();
  EXPECT_EQ(gamma->response.kind, CameraResponse::Kind::kGamma);
  EXPECT_DOUBLE_EQ(gamma->response.gamma, 2.4);
  CameraProfile calibrated = DefaultCameraProfile();
  calibrated.response.kind = CameraResponse::Kind::kTable;
  for (int i = 0; i < 256; ++i) calibrated.response.table.push_back(std::pow(i / 255.0, 2.1));
  auto back = ParseCameraProfileYaml(ToCameraProfileYaml(calibrated), "p.yaml");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  ASSERT_EQ(back->response.table.size(), 256u);
  EXPECT_DOUBLE_EQ(back->response.table[77], calibrated.response.table[77]);
  auto linear = ParseCameraProfileYaml(ToCameraProfileYaml([] {
                                         CameraProfile p = DefaultCameraProfile();
                                         p.response = CameraResponse::Linear();
                                         return p;
                                       }()),
                                       "p.yaml");
  ASSERT_TRUE(linear.ok());
  EXPECT_EQ(linear->response.kind, CameraResponse::Kind::kLinear);
  // Bad input names the file, line and field.
  auto bad = ParseCameraProfileYaml(base + "response: sRGB\n", "p.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("p.yaml:4: response:"), std::string::npos) << bad.error().message;
  auto short_table = ParseCameraProfileYaml(base + "response: {table: [0, 0.5, 1]}\n", "p.yaml");
  ASSERT_FALSE(short_table.ok());
  EXPECT_NE(short_table.error().message.find("256"), std::string::npos) << short_table.error().message;
}

}  // namespace
}  // namespace plantshadow
