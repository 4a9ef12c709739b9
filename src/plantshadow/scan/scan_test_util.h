// Tests only: a ScanContext on a plant's virtual camera, with libapriltag's
// default detector and the default camera profile, the way RunCapture sets up a
// scan on `sim:`. The bench owns everything the context refers to.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/core/error.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/scan/scan_context.h"
#include "plantshadow/vision/apriltag_detector.h"

namespace plantshadow::scan_test {

class SimScanBench {
 public:
  static Result<std::unique_ptr<SimScanBench>> Create(Plant plant) {
    std::unique_ptr<SimScanBench> bench(new SimScanBench(std::move(plant)));
    auto camera = SimPtzCamera::Create(bench->plant_);
    if (!camera.ok()) return camera.error();
    bench->camera_ = std::move(camera.value());
    auto detector = AprilTagDetector::Create({});
    if (!detector.ok()) return detector.error();
    bench->detector_.emplace(std::move(detector.value()));
    bench->ctx_.emplace(ScanContext{*bench->camera_, *bench->detector_, bench->profile_.zoom,
                                    bench->profile_.ApproachCorrection(), bench->plant_, {}});
    return bench;
  }
  static Result<std::unique_ptr<SimScanBench>> FromScenario(const std::string& name) {
    Result<Plant> plant = LoadScenario(name);
    if (!plant.ok()) return plant.error();
    return Create(std::move(plant.value()));
  }

  const Plant& plant() const { return plant_; }
  SimPtzCamera& camera() { return *camera_; }
  AprilTagDetector& detector() { return *detector_; }
  const CameraProfile& profile() const { return profile_; }
  ScanContext& ctx() { return *ctx_; }

 private:
  explicit SimScanBench(Plant plant) : plant_(std::move(plant)), profile_(DefaultCameraProfile()) {}

  Plant plant_;
  CameraProfile profile_;
  std::unique_ptr<SimPtzCamera> camera_;
  std::optional<AprilTagDetector> detector_;
  std::optional<ScanContext> ctx_;
};

}  // namespace plantshadow::scan_test
