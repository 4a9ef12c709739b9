#include "plantshadow/capture/capture.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "plantshadow/core/atomic_file.h"
#include "plantshadow/capture/session.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/cameras.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/survey/report.h"
#include "plantshadow/testing/detector_test_util.h"

namespace plantshadow {
namespace {

using vision_test::SharedDetector;

TEST(Capture, PaperLineFastAdjustedFindsEveryFacilityAccurately) {
  auto plant = LoadScenario("paper-line");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  auto camera = OpenCamera(*plant, "", 11u);
  ASSERT_TRUE(camera.ok()) << camera.error().ToString();
  auto capture = RunCapture(*plant, **camera, SharedDetector(), {});
  ASSERT_TRUE(capture.ok()) << capture.error().ToString();
  const Shadow& shadow = capture->solution.shadow;
  EXPECT_TRUE(capture->observations.missing_tags.empty());
  auto acc = CompareWithTruth(shadow, plant->simulation);
  ASSERT_TRUE(acc.has_value());
  EXPECT_EQ(acc->facilities.size(), plant->facilities.size());
  // The scenario has no survey or mounting error: only the camera's own noise.
  EXPECT_LT(acc->max_xy_error, 0.010) << capture->report_json;
  EXPECT_LT(RadToDeg(acc->max_abs_yaw_error), 0.3) << capture->report_json;
  EXPECT_GT(capture->observations.TotalSeconds(), 5.0);
  EXPECT_LT(capture->observations.TotalSeconds(), 120.0);
}

// The family of the plant file is the family the capture detects: paper-line
// printed in tag36h11 or tagStandard41h12 (each family's default error bits)
// finds every tag and is as accurate as in tagStandard52h13.
TEST(Capture, EveryFamilyOfThePlantFileIsTheOneDetected) {
  for (const std::string family : {"tag36h11", "tagStandard41h12"}) {
    auto plant = LoadScenario("paper-line");
    ASSERT_TRUE(plant.ok()) << plant.error().ToString();
    plant->markers.family = family;
    const AprilTagDetectorOptions options = DetectorOptionsFor(*plant, DefaultCameraProfile());
    EXPECT_EQ(options.families, std::vector<std::string>{family});
    auto detector = AprilTagDetector::Create(options);
    ASSERT_TRUE(detector.ok()) << detector.error().ToString();
    auto camera = OpenCamera(*plant, "", 11u);
    ASSERT_TRUE(camera.ok()) << camera.error().ToString();
    auto capture = RunCapture(*plant, **camera, *detector, {});
    ASSERT_TRUE(capture.ok()) << family << ": " << capture.error().ToString();
    std::string missing;
    for (int id : capture->observations.missing_tags) missing += " " + std::to_string(id);
    EXPECT_TRUE(capture->observations.missing_tags.empty()) << family << ": missing" << missing;
    auto acc = CompareWithTruth(capture->solution.shadow, plant->simulation);
    ASSERT_TRUE(acc.has_value());
    EXPECT_EQ(acc->facilities.size(), plant->facilities.size()) << family;
    EXPECT_LT(acc->max_xy_error, 0.010) << family << ": " << capture->report_json;
    EXPECT_LT(RadToDeg(acc->max_abs_yaw_error), 0.3) << family;
  }
}

// A column between the camera and F4's mark (and nothing else): the scan says
// the mark is hidden at the planned layout instead of sweeping the whole hall
// for it, and measures everything else as before.
TEST(Capture, AMarkHiddenAtThePlannedLayoutIsReportedNotSearchedFor) {
  auto yaml = ScenarioYaml("paper-line");
  ASSERT_TRUE(yaml.ok());
  std::string hidden_yaml = *yaml;
  const std::string columns = "  columns:\n";
  ASSERT_NE(hidden_yaml.find(columns), std::string::npos);
  hidden_yaml.insert(hidden_yaml.find(columns) + columns.size(),
                     "    - {id: C9, x: 14.25, y: 9.65, size: [0.2, 0.2]}\n");
  auto plant = ParsePlantYaml(hidden_yaml, "hidden.yaml");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  const int f4_tag = plant->FindFacility("F4")->tag_id;

  auto reference_plant = LoadScenario("paper-line");
  ASSERT_TRUE(reference_plant.ok());
  auto reference_camera = OpenCamera(*reference_plant, "", 11u);
  ASSERT_TRUE(reference_camera.ok());
  auto reference = RunCapture(*reference_plant, **reference_camera, SharedDetector(), {});
  ASSERT_TRUE(reference.ok()) << reference.error().ToString();

  auto camera = OpenCamera(*plant, "", 11u);
  ASSERT_TRUE(camera.ok()) << camera.error().ToString();
  auto capture = RunCapture(*plant, **camera, SharedDetector(), {});
  ASSERT_TRUE(capture.ok()) << capture.error().ToString();
  EXPECT_EQ(capture->observations.missing_tags, std::vector<int>{f4_tag});
  EXPECT_EQ(capture->observations.hidden_tags, std::vector<int>{f4_tag});
  EXPECT_NE(capture->report_json.find("hidden from the camera"), std::string::npos) << capture->report_json;
  // No sweep of the hall: the same rough time as the capture without the column.
  EXPECT_NEAR(capture->observations.rough_scan_seconds, reference->observations.rough_scan_seconds, 1.0);
  EXPECT_LT(capture->observations.TotalSeconds(), reference->observations.TotalSeconds() + 1.0);
  auto acc = CompareWithTruth(capture->solution.shadow, plant->simulation);
  ASSERT_TRUE(acc.has_value());
  EXPECT_EQ(acc->facilities.size(), plant->facilities.size() - 1);
  EXPECT_LT(acc->max_xy_error, 0.010);
}

// A plant with a cameras: list is never captured as if it had one camera; the
// one-camera plant of each of its cameras opens.
TEST(CaptureSessionCameras, RefusesAListAndOpensOneCameraOfIt) {
  const Plant site = LoadScenario("plant-site").value();
  SessionOptions options;
  options.out_dir = std::filesystem::temp_directory_path() / "plantshadow_multicam_refused";
  auto refused = CaptureSession::Open(site, options);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("cameras: list (CAM1, CAM2, CAM3, CAM4, CAM5, CAM6)"), std::string::npos)
      << refused.error().message;
  EXPECT_FALSE(std::filesystem::exists(options.out_dir));
  auto one = CaptureSession::Open(PlantForCamera(site, "CAM5").value(), options);
  ASSERT_TRUE(one.ok()) << one.error().ToString();
  EXPECT_EQ(one->plant().camera.id, "CAM5");
}

}  // namespace
}  // namespace plantshadow
