#include "plantshadow/model/shadow.h"

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

Shadow SampleShadow() {
  Shadow s;
  s.plant_name = "paper-line";
  s.hall_name = "Hall 1";
  s.captured_at = "2026-12-12T12:00:00Z";
  s.camera = "sim:paper-line";
  s.method = "adjusted";
  s.strategy = "fast";
  s.camera_seconds = 61.25;
  s.plant_from_camera = Rigid3d(RotZ(0.4) * RotX(kPi - 0.01), Eigen::Vector3d(5.0, 6.0, 7.0));
  for (int i = 0; i < 6; ++i) s.camera_covariance(i, i) = 1e-6 * (i + 1);
  s.camera_covariance(0, 3) = s.camera_covariance(3, 0) = 2e-7;
  FacilityResult f;
  f.id = "F1";
  f.name = "Press";
  f.kind = "press";
  f.tag_id = 7;
  f.found = true;
  f.observations = 2;
  f.plant_from_facility = {{3.25, 4.5, 0.0}, DegToRad(179.5)};
  f.plant_from_marker = {{3.0, 4.0, 1.0}, DegToRad(-90.25)};
  f.covariance << 4e-6, 1e-7, 0, 1e-7, 9e-6, 0, 0, 0, 1e-5;
  s.facilities.push_back(f);
  LandmarkResult l;
  l.id = "L3";
  l.tag_id = 102;
  l.found = true;
  l.rejected = true;
  l.residual = DegToRad(0.9);
  l.normalized_residual = 30.0;
  l.message = "bumped?";
  s.landmarks.push_back(l);
  return s;
}

TEST(Shadow, JsonRoundTrip) {
  const Shadow s = SampleShadow();
  auto back = ShadowFromJson(ShadowToJson(s), "layout.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(back->plant_name, s.plant_name);
  EXPECT_LT((back->plant_from_camera.translation - s.plant_from_camera.translation).norm(), 1e-12);
  EXPECT_LT(back->plant_from_camera.rotation.angularDistance(s.plant_from_camera.rotation), 1e-12);
  EXPECT_LT((back->camera_covariance - s.camera_covariance).norm(), 1e-18);
  ASSERT_EQ(back->facilities.size(), 1u);
  const FacilityResult& f = back->facilities[0];
  EXPECT_NEAR(f.plant_from_facility.yaw, DegToRad(179.5), 1e-12);
  EXPECT_NEAR(f.plant_from_marker.position.z(), 1.0, 1e-12);
  EXPECT_NEAR(f.SigmaY(), 3e-3, 1e-12);
  EXPECT_TRUE(back->landmarks[0].rejected);
  EXPECT_NEAR(back->landmarks[0].residual, DegToRad(0.9), 1e-12);
  EXPECT_EQ(back->FindFacility("F1")->tag_id, 7);
  EXPECT_EQ(back->FindFacility("nope"), nullptr);
}

TEST(Shadow, BadJsonNamesFileAndField) {
  auto bad = ShadowFromJson("{not json", "out/layout.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("out/layout.json"), std::string::npos);

  std::string text = ShadowToJson(SampleShadow());
  const auto pos = text.find("\"yaw_deg\": 179.5");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 16, "\"yaw_deg\": \"x\"");
  auto wrong = ShadowFromJson(text, "layout.json");
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().message, "layout.json: $.facilities[0].pose.yaw_deg: expected a finite number");
}

TEST(Shadow, JointSolveCamerasAndWhoMeasuredEachFacilityRoundTrip) {
  Shadow s = SampleShadow();
  EXPECT_EQ(ShadowToJson(s).find("\"cameras\""), std::string::npos);  // one-camera layouts unchanged
  ASSERT_FALSE(s.facilities.empty());
  s.facilities[0].cameras = {"CAM1", "CAM2"};
  ShadowCamera c;
  c.id = "CAM2";
  c.camera = "sim: seed 3";
  c.plant_from_camera = Rigid3d(Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5), Eigen::Vector3d(60.0, 15.0, 9.4));
  c.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-6;
  c.covariance(0, 5) = c.covariance(5, 0) = 2e-7;
  s.cameras = {c};
  auto back = ShadowFromJson(ShadowToJson(s), "layout.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(back->facilities[0].cameras, (std::vector<std::string>{"CAM1", "CAM2"}));
  ASSERT_EQ(back->cameras.size(), 1u);
  EXPECT_EQ(back->cameras[0].id, "CAM2");
  EXPECT_EQ(back->cameras[0].camera, "sim: seed 3");
  EXPECT_LT((back->cameras[0].plant_from_camera.translation - c.plant_from_camera.translation).norm(), 1e-12);
  EXPECT_LT(back->cameras[0].plant_from_camera.rotation.angularDistance(c.plant_from_camera.rotation), 1e-12);
  EXPECT_LT((back->cameras[0].covariance - c.covariance).norm(), 1e-18);
  std::string bad = ShadowToJson(s);
  bad.replace(bad.find("\"CAM1\""), 6, "17");
  auto refused = ShadowFromJson(bad, "layout.json");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("$.facilities[0].cameras[0]"), std::string::npos) << refused.error().message;
}

}  // namespace
}  // namespace plantshadow
