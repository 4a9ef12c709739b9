// SimPtzCamera: the virtual Axis M5525-E behind the PtzCamera interface, on a
// virtual clock. The embedded default of the product and the test bench.
//
// Contract (camera/ptz_camera.h, with camera time on a VirtualClock; the wall
// clock is never slept on):
//   MoveAbsolute(target, f) at clock time t: the clock advances by the command
//     latency (the round trip of the HTTP command); the motion starts then, or
//     when a motion still under way ends (commands queue, they do not blend), and
//     lasts PtzMechanics::Move()'s duration; the camera is at rest `settle_time_s`
//     after the motion ends, plus ImagingModel::autofocus_time_s when the zoom
//     changed, minus MechanicsModel::rest_report_lead_s (a camera that reports
//     rest before its axes have stopped; never before the motion starts). A bad
//     command is a kInvalidArgument error and changes nothing (and costs the
//     latency, like a real "Error:" reply).
//   WaitUntilIdle(timeout): advances the clock to the rest time, or by `timeout`
//     and returns kTimeout when the rest time is further away than that.
//   GetPosition(): the reported (quantised) position; free of clock time.
//   GrabFrame(): the stream has frames exposed at k / frame_rate_hz, delivered
//     stream_latency_s later. Returns the first frame k not returned before whose
//     exposure began at or after the rest time (and at least the newest delivered
//     one), advancing the clock to its delivery; rendered at the TRUE pose
//     (mechanics.h errors, simulation->plant_from_camera) with the zoom's
//     intrinsics. Frame::position is the reported position. A frame exposed
//     before the axes stopped (only with rest_report_lead_s > 0) is rendered at
//     the pose of mid-exposure along the move's trapezoidal profile (each axis
//     its own, mechanics.h) and smeared by the motion of the optical axis's image
//     over ImagingModel::exposure_time_s (renderer.h); TruthOf gives that pose's corners.
//   Limits: endless pan, tilt -90..0 deg, zoom 1..9999, 1.8..150 deg/s.
// TruthOf(frame): the true pixel corners of every tag in a frame this camera
// returned (renderer.h's TagTruth), looked up by the frame's timestamp among the
// last 256 frames; kNotFound otherwise.
// Seeding: simulation->seed seeds the mechanics' scatter and, with the frame
// index k, every frame's noise: the same seed and commands give the same frames.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/camera/sim/mechanics.h"
#include "plantshadow/camera/sim/renderer.h"
#include "plantshadow/camera/sim/scene.h"
#include "plantshadow/core/clock.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

struct SimCameraOptions {
  double start_time_s = 0.0;  // the virtual clock's start
  RendererOptions renderer;
  Status Check() const;
};

class SimPtzCamera final : public PtzCamera {
 public:
  // Errors: the plant has no simulation section or a bad scene/mechanics/imaging
  // model (scene.h, CheckMechanicsModel, CheckImagingModel).
  static Result<std::unique_ptr<SimPtzCamera>> Create(const Plant& plant, const SimCameraOptions& options = {});

  Status MoveAbsolute(const PtzPosition& target, double speed) override;
  Status WaitUntilIdle(double timeout_s) override;
  Result<PtzPosition> GetPosition() override;
  Result<PtzLimits> GetLimits() override;
  Result<Frame> GrabFrame() override;
  Clock& clock() override { return clock_; }
  std::string Describe() const override;

  // Simulation only (not part of PtzCamera).
  Result<std::vector<TagTruth>> TruthOf(const Frame& frame) const;
  // The view the next frame would be rendered with (true pose, current zoom).
  RenderView CurrentView(std::uint64_t frame_index) const;
  const PtzMechanics& mechanics() const { return mechanics_; }
  const SceneRenderer& renderer() const { return renderer_; }
  double rest_time() const { return rest_time_; }

 private:
  SimPtzCamera(std::string plant_name, Scene scene, const SimulationSpec& sim, const SimCameraOptions& options);

  std::string plant_name_;
  SimulationSpec sim_;
  VirtualClock clock_;
  PtzMechanics mechanics_;
  SceneRenderer renderer_;
  double motion_end_time_ = 0.0;
  double rest_time_ = 0.0;
  std::int64_t last_frame_index_ = -1;
  // The last move, for frames exposed before it ends (rest_report_lead_s).
  struct Motion {
    double start = 0.0;
    double pan_deg = 0.0;  // signed, the way it turns
    double tilt_deg = 0.0;
    double speed_deg_s = 1.0;
  };
  Motion last_motion_;
  Eigen::Vector2d RemainingMotionDeg(double t) const;  // of pan and tilt still to go at time t
  Eigen::Matrix3d TrueCameraFromViewAt(double t) const;
  struct KeptView {
    double timestamp;
    RenderView view;
  };
  std::deque<KeptView> recent_views_;
};

}  // namespace plantshadow
