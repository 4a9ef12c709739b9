#include "plantshadow/camera/sim/sim_ptz_camera.h"

#include <cmath>
#include <sstream>

#include "plantshadow/camera/sim/sim_intrinsics.h"
#include "plantshadow/core/units.h"

namespace plantshadow {

namespace {
constexpr std::size_t kKeptViews = 256;
}  // namespace

Status SimCameraOptions::Check() const {
  if (!std::isfinite(start_time_s) || start_time_s < 0.0) {
    return MakeError(ErrorCode::kInvalidArgument, "sim camera: start_time_s must be finite and >= 0");
  }
  return renderer.Check();
}

Result<std::unique_ptr<SimPtzCamera>> SimPtzCamera::Create(const Plant& plant, const SimCameraOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  Result<Scene> scene = BuildScene(plant);
  if (!scene.ok()) return scene.error();
  const std::string where = plant.source_path.empty() ? plant.name : plant.source_path;
  const Status mechanics = CheckMechanicsModel(plant.simulation->mechanics);
  if (!mechanics.ok()) return mechanics.error().WithContext(where);
  const Status imaging = CheckImagingModel(plant.simulation->imaging);
  if (!imaging.ok()) return imaging.error().WithContext(where);
  return std::unique_ptr<SimPtzCamera>(
      new SimPtzCamera(plant.name, std::move(scene).value(), *plant.simulation, options));
}

SimPtzCamera::SimPtzCamera(std::string plant_name, Scene scene, const SimulationSpec& sim,
                           const SimCameraOptions& options)
    : plant_name_(std::move(plant_name)),
      sim_(sim),
      clock_(options.start_time_s),
      mechanics_(sim.mechanics, sim.seed),
      renderer_(std::move(scene), sim.imaging, sim.seed, options.renderer),
      motion_end_time_(options.start_time_s),
      rest_time_(options.start_time_s) {}

Status SimPtzCamera::MoveAbsolute(const PtzPosition& target, double speed) {
  const MechanicsModel& m = sim_.mechanics;
  clock_.SleepFor(m.command_latency_s);
  const PtzPosition before = mechanics_.Reported();
  const Result<double> duration = mechanics_.Move(target, speed);
  if (!duration.ok()) return duration.error();
  const PtzPosition after = mechanics_.Reported();
  const double start = std::max(clock_.Now(), motion_end_time_);
  motion_end_time_ = start + *duration;
  rest_time_ = std::max(start, motion_end_time_ + m.settle_time_s - m.rest_report_lead_s);
  if (after.zoom != before.zoom) rest_time_ += sim_.imaging.autofocus_time_s;
  last_motion_.start = start;
  last_motion_.pan_deg = RadToDeg(WrapAngle(after.pan - before.pan));
  last_motion_.tilt_deg = RadToDeg(after.tilt - before.tilt);
  last_motion_.speed_deg_s = AxisSpeedDegPerS(m, speed);
  return Status::Ok();
}

Eigen::Vector2d SimPtzCamera::RemainingMotionDeg(double t) const {
  const double a = sim_.mechanics.acceleration_deg_s2, v = last_motion_.speed_deg_s;
  const double tau = t - last_motion_.start;
  auto remaining = [&](double d) {
    return std::copysign(std::abs(d) - TrapezoidalProgress(std::abs(d), v, a, tau), d);
  };
  return {remaining(last_motion_.pan_deg), remaining(last_motion_.tilt_deg)};
}

Eigen::Matrix3d SimPtzCamera::TrueCameraFromViewAt(double t) const {
  const Eigen::Matrix3d at_rest = mechanics_.TrueCameraFromView();
  const Eigen::Vector2d left = RemainingMotionDeg(t);
  if (left.isZero()) return at_rest;
  const PanTilt axes = mechanics_.TrueAxes();
  const PanTilt then{axes.pan - DegToRad(left.x()), axes.tilt - DegToRad(left.y())};
  return CameraFromViewRotation(then) * CameraFromViewRotation(axes).transpose() * at_rest;
}

Status SimPtzCamera::WaitUntilIdle(double timeout_s) {
  if (!(timeout_s >= 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "sim camera: WaitUntilIdle timeout must be >= 0 seconds");
  }
  const double now = clock_.Now();
  if (rest_time_ - now > timeout_s) {
    clock_.AdvanceTo(now + timeout_s);
    std::ostringstream msg;
    msg << "sim camera: still moving after " << timeout_s << " s (at rest in " << (rest_time_ - now) << " s)";
    return MakeError(ErrorCode::kTimeout, msg.str());
  }
  clock_.AdvanceTo(rest_time_);
  return Status::Ok();
}

Result<PtzPosition> SimPtzCamera::GetPosition() { return mechanics_.Reported(); }

Result<PtzLimits> SimPtzCamera::GetLimits() {
  PtzLimits limits;
  limits.min_pan = -kPi;
  limits.max_pan = kPi;
  limits.endless_pan = true;
  limits.min_tilt = -0.5 * kPi;
  limits.max_tilt = 0.0;
  limits.min_zoom = kSimMinZoom;
  limits.max_zoom = kSimMaxZoom;
  limits.min_speed_rad_s = DegToRad(sim_.mechanics.min_speed_deg_s);
  limits.max_speed_rad_s = DegToRad(sim_.mechanics.max_speed_deg_s);
  return limits;
}

RenderView SimPtzCamera::CurrentView(std::uint64_t frame_index) const {
  RenderView view;
  view.plant_from_camera = sim_.plant_from_camera;
  view.camera_from_view = mechanics_.TrueCameraFromView();
  view.intrinsics = SimIntrinsicsAtZoom(sim_.imaging, mechanics_.Reported().zoom);
  view.frame_index = frame_index;
  return view;
}

Result<Frame> SimPtzCamera::GrabFrame() {
  const double period = 1.0 / sim_.mechanics.frame_rate_hz;
  const double latency = sim_.mechanics.stream_latency_s;
  // First exposure at or after the rest time (1 ns slack against rounding).
  const auto after_rest = static_cast<std::int64_t>(std::ceil(rest_time_ / period - 1e-9));
  const auto newest = static_cast<std::int64_t>(std::floor((clock_.Now() - latency) / period + 1e-9));
  const std::int64_t k = std::max({after_rest, newest, last_frame_index_ + 1});
  last_frame_index_ = k;
  const double delivered = static_cast<double>(k) * period + latency;
  clock_.AdvanceTo(delivered);

  Frame frame;
  RenderView view = CurrentView(static_cast<std::uint64_t>(k));
  // A frame exposed while the head still moves (rest_report_lead_s): the pose at
  // mid-exposure, smeared by the image motion of the optical axis over the exposure.
  const double exposure_start = static_cast<double>(k) * period;
  const double shutter = sim_.imaging.exposure_time_s;
  if (!RemainingMotionDeg(exposure_start).isZero()) {
    view.camera_from_view = TrueCameraFromViewAt(exposure_start + 0.5 * shutter);
    const Eigen::Vector3d axis = view.camera_from_view.col(2);
    auto pixel = [&](double t) {
      const Eigen::Vector3d x = TrueCameraFromViewAt(t).transpose() * axis;
      return Eigen::Vector2d(view.intrinsics.fx * x.x() / x.z(), view.intrinsics.fy * x.y() / x.z());
    };
    view.motion_blur_px = pixel(exposure_start + shutter) - pixel(exposure_start);
  }
  frame.image = renderer_.Render(view);
  frame.timestamp = delivered;
  frame.position = mechanics_.Reported();
  recent_views_.push_back({delivered, view});
  if (recent_views_.size() > kKeptViews) recent_views_.pop_front();
  return frame;
}

Result<std::vector<TagTruth>> SimPtzCamera::TruthOf(const Frame& frame) const {
  for (auto it = recent_views_.rbegin(); it != recent_views_.rend(); ++it) {
    if (it->timestamp == frame.timestamp) return renderer_.Truth(it->view);
  }
  return MakeError(ErrorCode::kNotFound, "sim camera: no frame with timestamp " + std::to_string(frame.timestamp) +
                                             " among the last " + std::to_string(kKeptViews) + " frames");
}

std::string SimPtzCamera::Describe() const {
  return "virtual Axis M5525-E (sim:) of plant '" + plant_name_ + "', seed " + std::to_string(sim_.seed);
}

}  // namespace plantshadow
