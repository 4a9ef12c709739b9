// MeasureMotionLatency: a PTZ camera's command-to-motion latency — the time from
// the camera's answer to a move command to the first position reading that shows
// the camera moving (ONVIF PTZ moves are non-blocking; real cameras begin 0.3-1 s
// after the command). Stored in the camera profile (motion.start_latency_s); the drivers
// wait twice that (+ 0.25 s) for a move to begin before they count readings as rest
// (camera_profile.h MotionStartTimeout, rest_wait.h).
//
// Procedure: `moves` pan steps of `step_deg` at `speed`, alternating in direction
// (inside the camera's pan range), each from rest. The clock starts when
// MoveAbsolute has returned (the camera accepted the command: where the drivers'
// wait for the motion to begin starts too) and stops when a GetPosition reply
// differs from the reading at rest before the command (SamePosition), polled every
// `poll_interval_s`; so a sample is an upper bound by up to one poll interval and
// one reading's round trip: what the drivers must wait for. Then the move is
// waited for to end (WaitUntilIdle).
//
// Errors: a camera that shows no motion within `timeout_s` of a command is a
// kTimeout naming the camera and the move; the drivers' errors as they come.
#pragma once

#include <vector>

#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/core/error.h"

namespace plantshadow {

struct MotionLatencyOptions {
  int moves = 5;
  double step_deg = 2.0;
  double speed = 1.0;  // fraction of the fastest
  double poll_interval_s = 0.005;
  double timeout_s = 10.0;
  Status Check() const;
};

struct MotionLatencyResult {
  std::vector<double> samples_s;  // one per move, in order
  double median_s = 0;
  double max_s = 0;
  // `profile` with motion_start_latency_s = max_s and the median.
  CameraProfile ApplyTo(CameraProfile profile) const;
};

Result<MotionLatencyResult> MeasureMotionLatency(PtzCamera& camera, const MotionLatencyOptions& options);

}  // namespace plantshadow
