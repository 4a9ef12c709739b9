#include "plantshadow/calibrate/zoom_calibration.h"

#include <random>

#include <gtest/gtest.h>

#include "plantshadow/camera/sim/sim_intrinsics.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/testing/detector_test_util.h"

namespace plantshadow {
namespace {

using vision_test::SharedDetector;

// Synthetic corners projected with a known f: the fit returns it.
TEST(FitFocalLength, RecoversTheFocalLengthOfExactProjections) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const double f = 4321.0, cx = 959.5, cy = 539.5;
  std::vector<CornerSighting> sightings;
  for (int t = 0; t < 3; ++t) {
    CornerSighting s;
    const Eigen::Vector3d centre(u(rng), u(rng), 6.0);
    for (size_t i = 0; i < 4; ++i) {
      const Eigen::Vector3d x =
          centre + Eigen::Vector3d(i == 1 || i == 2 ? 0.03 : -0.03, i >= 2 ? 0.03 : -0.03,
                                   0.01 * static_cast<double>(i));
      s.directions_in_camera[i] = x.normalized();
      s.pixels[i] = Eigen::Vector2d(cx + f * x.x() / x.z(), cy + f * x.y() / x.z());
    }
    sightings.push_back(s);
  }
  double rms = 1.0;
  EXPECT_NEAR(FitFocalLength(sightings, cx, cy, &rms), f, 1e-6 * f);
  EXPECT_LT(rms, 1e-10);
}

TEST(CalibrateZoom, RecoversTheVirtualCamerasFocalLengths) {
  Plant plant = LoadScenario("paper-line").value();
  plant.simulation->seed = 5;
  // A lens unlike the profile's default (59.2 .. 6.0 deg), so the initial model cannot pass.
  plant.simulation->imaging.hfov_wide_deg = 55.0;
  plant.simulation->imaging.hfov_tele_deg = 6.6;
  auto camera = SimPtzCamera::Create(plant);
  ASSERT_TRUE(camera.ok()) << camera.error().ToString();
  auto layout = ReferenceLayoutFromPlant(plant);
  ASSERT_TRUE(layout.ok()) << layout.error().ToString();
  ZoomCalibrationOptions options;
  options.zoom_steps = {1, 2500, 5000, 7500, 9999};
  auto result = CalibrateZoom(**camera, SharedDetector(), *layout, DefaultCameraProfile(), options);
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  ASSERT_EQ(result->steps.size(), 5u);
  for (const ZoomStepFit& step : result->steps) {
    const double truth = SimIntrinsicsAtZoom(plant.simulation->imaging, step.zoom).fx;
    EXPECT_NEAR(step.focal_px, truth, 0.01 * truth) << "zoom " << step.zoom;
    std::cout << "zoom " << step.zoom << ": f " << step.focal_px << " px, truth " << truth << " px ("
              << 100 * (step.focal_px / truth - 1) << " %), " << step.tags << " tags\n";
    EXPECT_GE(step.tags, 2) << "zoom " << step.zoom;
  }
  // Between the rows the table interpolates linearly, as the sim's lens model is.
  const double truth = SimIntrinsicsAtZoom(plant.simulation->imaging, 3333).fx;
  EXPECT_NEAR(result->model.IntrinsicsAt(3333).fx, truth, 0.01 * truth);
  EXPECT_TRUE(result->model.is_table());
}

}  // namespace
}  // namespace plantshadow
