// Tag sightings for calibrations: move the camera to a setting entering from a
// chosen side, wait for rest, grab one frame and find one tag in it.
//
// SightTag(camera, detector, zoom_model, tag_id, target, approach):
//   if approach.pre_offset != (0, 0): MoveAbsolute(target + pre_offset, pre_speed),
//   WaitUntilIdle; then MoveAbsolute(target, final_speed), WaitUntilIdle, GrabFrame,
//   Detect. A negative offset component enters that axis from below (toward
//   increasing angle), a positive one from above; a zero component leaves that axis
//   still (so its backlash and scatter stay as they were).
//   Returns the frame's reported position, the zoom model's intrinsics at the
//   reported zoom, the detection and the camera time; kNotFound (naming the tag,
//   the setting and what was seen) if the tag is not in the frame.
// ApparentDirection(s): the tag centre's direction in C taking the reported angles
//   as true (bearing.h BearingFromPixel): differences between sightings of a fixed
//   tag are differences of the axes' true angles (backlash, scatter).
// AxisFromKnownDirection(s, d): the true pan/tilt of the optical axis for which the
//   tag centre's pixel ray points along the known direction d (in C):
//   CameraFromViewRotation(axis) * ray(pixel) = d, solved by fixed-point iteration
//   (to 1e-12 rad for pixel offsets of a few degrees); ignores the tilt-axis
//   offset's rotation of the pixel ray (second order: c * offset).
#pragma once

#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/camera/zoom_model.h"
#include "plantshadow/core/error.h"
#include "plantshadow/geometry/bearing.h"
#include "plantshadow/vision/apriltag_detector.h"

namespace plantshadow {

struct ApproachMove {
  PanTilt pre_offset{0.0, 0.0};  // radians, added to the target for the first move
  double pre_speed = 1.0;
  double final_speed = 0.01;
};

struct TagSighting {
  PtzPosition reported;
  Intrinsics intrinsics;
  TagDetection detection;
  double camera_time = 0.0;
};

Result<TagSighting> SightTag(PtzCamera& camera, const AprilTagDetector& detector, const ZoomModel& zoom, int tag_id,
                             const PtzPosition& target, const ApproachMove& approach, double wait_timeout_s = 60.0);

PanTilt ApparentDirection(const TagSighting& sighting);

PanTilt AxisFromKnownDirection(const TagSighting& sighting, const Eigen::Vector3d& direction_in_camera);

}  // namespace plantshadow
