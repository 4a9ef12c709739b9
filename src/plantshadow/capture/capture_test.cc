#include "plantshadow/capture/capture.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/survey/report.h"

namespace plantshadow {
namespace {

AprilTagDetector& Detector() {
  static AprilTagDetector detector = std::move(AprilTagDetector::Create({}).value());
  return detector;
}

TEST(Capture, PaperLineFastAdjustedFindsEveryFacilityAccurately) {
  auto plant = LoadScenario("paper-line");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  auto camera = OpenCamera(*plant, "", 11u);
  ASSERT_TRUE(camera.ok()) << camera.error().ToString();
  auto capture = RunCapture(*plant, **camera, Detector(), {});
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

}  // namespace
}  // namespace plantshadow
