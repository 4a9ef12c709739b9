#include "plantshadow/calibrate/tag_sighting.h"

#include <cmath>
#include <sstream>

#include "plantshadow/core/units.h"

namespace plantshadow {

Result<TagSighting> SightTag(PtzCamera& camera, const AprilTagDetector& detector, const ZoomModel& zoom, int tag_id,
                             const PtzPosition& target, const ApproachMove& approach, double wait_timeout_s) {
  if (approach.pre_offset.pan != 0.0 || approach.pre_offset.tilt != 0.0) {
    PtzPosition pre = target;
    pre.pan += approach.pre_offset.pan;
    pre.tilt = std::clamp(target.tilt + approach.pre_offset.tilt, -kPi / 2, 0.0);
    PS_RETURN_IF_ERROR(camera.MoveAbsolute(pre, approach.pre_speed));
    PS_RETURN_IF_ERROR(camera.WaitUntilIdle(wait_timeout_s));
  }
  PS_RETURN_IF_ERROR(camera.MoveAbsolute(target, approach.final_speed));
  PS_RETURN_IF_ERROR(camera.WaitUntilIdle(wait_timeout_s));
  auto frame = camera.GrabFrame();
  if (!frame.ok()) return frame.error();
  auto detections = detector.Detect(frame->image);
  if (!detections.ok()) return detections.error();
  std::ostringstream seen;
  for (const TagDetection& det : *detections) {
    if (det.id == tag_id) {
      TagSighting s;
      s.reported = frame->position;
      s.intrinsics = zoom.IntrinsicsAt(frame->position.zoom);
      s.detection = det;
      s.camera_time = frame->timestamp;
      return s;
    }
    seen << " " << det.id;
  }
  std::ostringstream msg;
  msg << camera.Describe() << ": tag " << tag_id << " not found at pan " << RadToDeg(target.pan) << " deg, tilt "
      << RadToDeg(target.tilt) << " deg, zoom " << target.zoom << " (tags seen:"
      << (detections->empty() ? std::string(" none") : seen.str()) << ")";
  return MakeError(ErrorCode::kNotFound, msg.str());
}

PanTilt ApparentDirection(const TagSighting& s) {
  return PanTiltFromBearing(
      BearingFromPixel({s.reported.pan, s.reported.tilt}, s.intrinsics, s.detection.centre));
}

PanTilt AxisFromKnownDirection(const TagSighting& s, const Eigen::Vector3d& direction_in_camera) {
  const Eigen::Vector3d ray = ViewRayFromPixel(s.intrinsics, s.detection.centre);
  const PanTilt wanted = PanTiltFromBearing(direction_in_camera);
  // Start from the reported setting (keeps the pan on the camera's branch).
  PanTilt axis{s.reported.pan, s.reported.tilt};
  for (int i = 0; i < 50; ++i) {
    const PanTilt got = PanTiltFromBearing(CameraFromViewRotation(axis) * ray);
    const double dpan = std::remainder(wanted.pan - got.pan, 2 * kPi);
    const double dtilt = wanted.tilt - got.tilt;
    axis.pan += dpan;
    axis.tilt += dtilt;
    if (std::abs(dpan) < 1e-13 && std::abs(dtilt) < 1e-13) break;
  }
  return axis;
}

}  // namespace plantshadow
