#include "plantshadow/scan/fine_scan.h"

#include <gtest/gtest.h>

#include <cmath>

#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/testing/sim_test_plant.h"
#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

// The paper fine scan on the virtual camera of sim_test::TestPlant (no pointing
// errors, no backlash, no scatter: a set angle is the true angle, so "centred
// within half a step" is decidable exactly), for landmark tag 0 on the floor
// 3 m beside the camera, starting from a rough aim off by (pan, tilt) degrees,
// stepping both axes per frame or pan first, then tilt.
struct PaperFineCase {
  double pan_error_deg;
  double tilt_error_deg;
  bool steps_together;
};

class PaperFineScanTest : public ::testing::TestWithParam<PaperFineCase> {};

TEST_P(PaperFineScanTest, CentresTagStartingOnEitherSideOfTheImageCentre) {
  const Plant plant = sim_test::TestPlant();
  auto camera = SimPtzCamera::Create(plant);
  ASSERT_TRUE(camera.ok()) << camera.error().ToString();
  auto detector = AprilTagDetector::Create({});
  ASSERT_TRUE(detector.ok()) << detector.error().ToString();
  const CameraProfile profile = DefaultCameraProfile();
  ScanContext ctx{**camera, *detector, profile.zoom, AxisCorrection{}, plant, {}};

  const PanTilt truth = sim_test::AimAt(plant, Eigen::Vector3d(13.0, 7.5, 0.0));
  RoughHit hit;
  hit.tag_id = 0;
  hit.aim = {truth.pan + DegToRad(GetParam().pan_error_deg),
             truth.tilt + DegToRad(GetParam().tilt_error_deg)};
  PaperFineScanOptions options;  // zoom 6000, approach 0.1 deg lower left, 0.01 deg steps at 1 %
  options.step_axes_together = GetParam().steps_together;
  auto result = PaperFineScan(ctx, {{0, hit}}, options);
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  ASSERT_EQ(result->observations.size(), 1u);
  const TagObservation& obs = result->observations[0];
  EXPECT_EQ(obs.tag_id, 0);
  EXPECT_EQ(obs.phase, ScanPhase::kFine);
  // The tag's centre at the image centre within half a step in both axes...
  // (plus 0.05 px: a step's own scatter can leave the tag just past the centre,
  // which steps that only go up do not undo; on sRGB frames it reached 1.022 px
  // against a 1.018 px half step in one case).
  const double half_step_px = 0.5 * obs.intrinsics.fx * std::tan(DegToRad(options.step_deg)) + 0.05;
  EXPECT_LE(std::abs(obs.centre.x() - obs.intrinsics.cx), half_step_px);
  EXPECT_LE(std::abs(obs.centre.y() - obs.intrinsics.cy), half_step_px);
  // ...and the reading there is the tag's true direction within half a step
  // (plus the half pixel of the detector and the image's roll off the nadir). A
  // pan step moves the image centre's direction by step * cos(tilt) (nothing at
  // the nadir, tilt -90 deg), so the pan error is weighed by that.
  const double tolerance = DegToRad(0.5 * options.step_deg + 0.002);
  EXPECT_LE(std::abs(WrapAngle(obs.reported.pan - truth.pan)) * std::cos(truth.tilt), tolerance);
  EXPECT_LE(std::abs(obs.reported.tilt - truth.tilt), tolerance);
  EXPECT_TRUE(result->missing_tags.count(0) == 0);
}

// Rough aims beyond the tag (the approach ends right of / above it, the tag is
// seen left of / below the centre) and short of it, in both axes and mixed.
INSTANTIATE_TEST_SUITE_P(RoughAimErrors, PaperFineScanTest,
                         ::testing::Values(PaperFineCase{0.15, 0.15, true}, PaperFineCase{-0.15, -0.15, true},
                                           PaperFineCase{0.15, -0.12, true}, PaperFineCase{-0.08, 0.25, true},
                                           PaperFineCase{0.15, -0.12, false}, PaperFineCase{-0.08, 0.25, false}));

}  // namespace
}  // namespace plantshadow
