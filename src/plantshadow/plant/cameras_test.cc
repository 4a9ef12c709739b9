#include "plantshadow/plant/cameras.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scene_check.h"
#include "plantshadow/testing/plant_test_util.h"

namespace plantshadow {
namespace {

using ::testing::HasSubstr;
using plant_test::ReplaceOnce;

// Line numbers matter: the tests below name them. CAM2 at x = 16 sees L2 (east
// wall, facing west); the west wall's L1 faces CAM1 only.
constexpr const char* kTwoCameras = R"(name: Two cameras
hall: {length: 20, width: 10, height: 6}
cameras:
  - id: CAM1
    uri: "sim:"
    approximate_position: {x: 4, y: 5, z: 5.5}
  - id: CAM2
    uri: "sim:"
    profile: cam2.yaml
    approximate_position: {x: 16, y: 5, z: 5.5}
markers: {size: 0.1, edge: outer}
landmarks:
  - {id: L1, tag_id: 0, x: 0, y: 2, z: 3, facing: wall, normal_yaw_deg: 0}
  - {id: L2, tag_id: 1, x: 20, y: 8, z: 3, facing: wall, normal_yaw_deg: 180}
facilities:
  - {id: T1, kind: table, tag_id: 10, marker: {x: 0, y: 0, z: 1, yaw_deg: 0}, box: {size: [1, 1, 1]}}
simulation:
  seed: 3
  cameras:
    CAM1: {x: 4.01, y: 5, z: 5.5, roll_deg: 180, pitch_deg: 0, yaw_deg: 0}
    CAM2: {x: 16, y: 4.98, z: 5.5, roll_deg: 179.5, pitch_deg: 0.3, yaw_deg: 90}
  facilities:
    T1: {x: 10, y: 5, yaw_deg: 0}
)";

std::string CameraParseError(const std::string& text) {
  auto plant = ParsePlantYaml(text, "c.yaml");
  return plant.ok() ? "(parsed without error)" : plant.error().message;
}

TEST(CameraList, ParsesEveryCameraAndItsTruth) {
  auto plant = ParsePlantYaml(kTwoCameras, "c.yaml");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  ASSERT_TRUE(HasCameraList(*plant));
  EXPECT_EQ(CameraIds(*plant), (std::vector<std::string>{"CAM1", "CAM2"}));
  EXPECT_EQ(plant->cameras[1].profile, "cam2.yaml");
  EXPECT_EQ(*plant->cameras[1].approximate_position, Eigen::Vector3d(16, 5, 5.5));
  const auto& truth = plant->simulation->plant_from_camera_by_id;
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_NEAR(truth.at("CAM2").translation.y(), 4.98, 1e-12);
  // The first camera stands for the plant where one camera is meant.
  EXPECT_EQ(plant->camera.id, "CAM1");
  EXPECT_NEAR(plant->simulation->plant_from_camera.translation.x(), 4.01, 1e-12);
  EXPECT_TRUE(ValidateScene(*plant).ok()) << ValidateScene(*plant).error().ToString();
}

TEST(CameraList, PlantForCameraIsTheOneCameraView) {
  auto plant = ParsePlantYaml(kTwoCameras, "c.yaml");
  ASSERT_TRUE(plant.ok());
  auto cam2 = PlantForCamera(*plant, "CAM2");
  ASSERT_TRUE(cam2.ok()) << cam2.error().ToString();
  EXPECT_FALSE(HasCameraList(*cam2));
  EXPECT_EQ(cam2->camera.id, "CAM2");
  EXPECT_EQ(cam2->camera.profile, "cam2.yaml");
  EXPECT_NEAR(cam2->simulation->plant_from_camera.translation.x(), 16.0, 1e-12);
  EXPECT_NEAR(RadToDeg(RollPitchYawFromRotation(cam2->simulation->plant_from_camera.RotationMatrix())[2]), 90.0, 1e-9);
  EXPECT_EQ(cam2->simulation->seed, 3u + 2u * 7919u);
  auto cam1 = PlantForCamera(*plant, "CAM1");
  ASSERT_TRUE(cam1.ok());
  EXPECT_NE(cam1->simulation->seed, cam2->simulation->seed);  // each camera its own noise
  auto none = PlantForCamera(*plant, "CAM9");
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.error().message, HasSubstr("no camera \"CAM9\""));
  EXPECT_THAT(none.error().message, HasSubstr("CAM1, CAM2"));
}

TEST(CameraList, RoundTripsThroughYaml) {
  auto plant = ParsePlantYaml(kTwoCameras, "c.yaml");
  ASSERT_TRUE(plant.ok());
  const std::string text = ToPlantYaml(*plant);
  EXPECT_THAT(text, HasSubstr("cameras:"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("\ncamera:")));
  auto again = ParsePlantYaml(text, "again.yaml");
  ASSERT_TRUE(again.ok()) << again.error().ToString() << "\n" << text;
  ASSERT_EQ(again->cameras.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(again->cameras[i].id, plant->cameras[i].id);
    EXPECT_EQ(again->cameras[i].uri, plant->cameras[i].uri);
    EXPECT_EQ(again->cameras[i].profile, plant->cameras[i].profile);
    EXPECT_EQ(*again->cameras[i].approximate_position, *plant->cameras[i].approximate_position);
    const auto& a = again->simulation->plant_from_camera_by_id.at(plant->cameras[i].id);
    const auto& b = plant->simulation->plant_from_camera_by_id.at(plant->cameras[i].id);
    EXPECT_LT((a.translation - b.translation).norm(), 1e-12);
    EXPECT_LT((a.RotationMatrix() - b.RotationMatrix()).norm(), 1e-12);
  }
}

TEST(CameraList, OneCameraFilesMeanOneCameraWithoutId) {
  const std::string one = ReplaceOnce(ReplaceOnce(kTwoCameras, R"(cameras:
  - id: CAM1
    uri: "sim:"
    approximate_position: {x: 4, y: 5, z: 5.5}
  - id: CAM2
    uri: "sim:"
    profile: cam2.yaml
    approximate_position: {x: 16, y: 5, z: 5.5}
)", "camera: {uri: \"sim:\"}\n"), R"(  cameras:
    CAM1: {x: 4.01, y: 5, z: 5.5, roll_deg: 180, pitch_deg: 0, yaw_deg: 0}
    CAM2: {x: 16, y: 4.98, z: 5.5, roll_deg: 179.5, pitch_deg: 0.3, yaw_deg: 90}
)", "  camera: {x: 10, y: 5, z: 5.5, roll_deg: 180, pitch_deg: 0, yaw_deg: 0}\n");
  auto plant = ParsePlantYaml(one, "one.yaml");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  EXPECT_FALSE(HasCameraList(*plant));
  EXPECT_EQ(CameraIds(*plant), std::vector<std::string>{""});
  ASSERT_TRUE(PlantForCamera(*plant, "").ok());
  EXPECT_FALSE(PlantForCamera(*plant, "CAM1").ok());
  EXPECT_THAT(ToPlantYaml(*plant), HasSubstr("\ncamera:"));
  // simulation.cameras in a one-camera plant is refused.
  EXPECT_THAT(CameraParseError(ReplaceOnce(one, "  camera: {x: 10", "  cameras: {}\n  camera: {x: 10")),
              HasSubstr("c.yaml:12: simulation.cameras: expected simulation.camera"));
}

TEST(CameraList, RefusesWhatCannotBeMeant) {
  const std::string t = kTwoCameras;
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "cameras:\n  - id: CAM1", "camera: {uri: \"sim:\"}\ncameras:\n  - id: CAM1")),
              HasSubstr("c.yaml:4: cameras: expected either camera: (one camera) or cameras: (a list of cameras), got both"));
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "  - id: CAM2", "  - id: CAM1")),
              HasSubstr("c.yaml:7: cameras[1].id: duplicate camera id \"CAM1\""));
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "  - id: CAM2", "  - id: cam/2")),
              HasSubstr("cameras[1].id: expected a camera id of 1 to 64 letters"));
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "    approximate_position: {x: 16, y: 5, z: 5.5}\n", "")),
              HasSubstr("c.yaml:7: cameras[1].approximate_position: missing"));
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "    approximate_position: {x: 4, y: 5, z: 5.5}", "    approximate_position: {x: 4, y: 5, z: 5.5}\n    zoom: 3")),
              HasSubstr("c.yaml:7: cameras[0].zoom: unknown key"));
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "    uri: \"sim:\"\n    profile", "    uri: \"vapix://root:secret@10.0.0.2\"\n    profile")),
              HasSubstr("cameras[1].uri: a password does not belong in the plant file"));
  EXPECT_THAT(CameraParseError(ReplaceOnce(ReplaceOnce(t, "uri: \"sim:\"", "uri: \"onvif://a@h\""), "uri: \"sim:\"", "uri: \"onvif://a@h\"")),
              HasSubstr("cameras[1].uri: the URI \"onvif://a@h\" is already another camera's"));
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "cameras:\n  - id: CAM1\n    uri: \"sim:\"\n    approximate_position: {x: 4, y: 5, z: 5.5}\n  - id: CAM2\n    uri: \"sim:\"\n    profile: cam2.yaml\n    approximate_position: {x: 16, y: 5, z: 5.5}\n", "cameras: []\n")),
              HasSubstr("c.yaml:3: cameras: expected a non-empty list of cameras"));
  // The simulation's truth: every camera, no other, never the one-camera key.
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "    CAM2: {x: 16, y: 4.98", "    CAM3: {x: 16, y: 4.98")),
              HasSubstr("c.yaml:21: simulation.cameras.CAM3: no camera has the id \"CAM3\""));
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "    CAM2: {x: 16, y: 4.98, z: 5.5, roll_deg: 179.5, pitch_deg: 0.3, yaw_deg: 90}\n", "")),
              HasSubstr("c.yaml:19: simulation.cameras: missing the true pose of camera \"CAM2\" (cameras[1])"));
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "  cameras:\n    CAM1", "  camera: {x: 1, y: 1, z: 5, roll_deg: 180, pitch_deg: 0, yaw_deg: 0}\n  cameras:\n    CAM1")),
              HasSubstr("c.yaml:19: simulation.camera: expected simulation.cameras"));
  EXPECT_THAT(CameraParseError(ReplaceOnce(t, "    CAM2: {x: 16, y: 4.98, z: 5.5, roll_deg: 179.5,", "    CAM2: {x: 16, y: 4.98, z: 5.5, roll_deg: \"179.5\",")),
              HasSubstr("c.yaml:21: simulation.cameras.CAM2.roll_deg: expected a number in degrees, got the quoted text"));
}

TEST(CameraList, SceneChecksEveryCameraAndTagsFaceAtLeastOne) {
  auto plant = ParsePlantYaml(kTwoCameras, "c.yaml");
  ASSERT_TRUE(plant.ok());
  Plant outside = *plant;
  outside.simulation->plant_from_camera_by_id.at("CAM2").translation.x() = 25.0;
  auto s = ValidateScene(outside);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("simulation.cameras.CAM2: the camera at"));
  Plant approx = *plant;
  approx.cameras[1].approximate_position->z() = 7.0;
  s = ValidateScene(approx);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("cameras[1] (CAM2).approximate_position:"));
  // L2 faces west: toward both cameras. Turned to face the east wall it faces neither.
  Plant away = *plant;
  away.landmarks[1].plant_from_tag_rotation = WallTagRotation(0.0, 0.0);
  s = ValidateScene(away);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("landmarks[1] (L2): the tag faces away from every one of the 2 cameras"));
  // Only CAM1 behind a landmark that faces +x at x = 5: the other camera is enough.
  Plant one_sees = *plant;
  one_sees.landmarks[0].position = Eigen::Vector3d(5.0, 2.0, 3.0);
  one_sees.simulation->plant_from_camera_by_id.at("CAM1").translation.x() = 2.0;
  EXPECT_TRUE(ValidateScene(one_sees).ok()) << ValidateScene(one_sees).error().ToString();
}

}  // namespace
}  // namespace plantshadow
