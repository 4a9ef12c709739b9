// Axis calibration of a PTZ camera (the paper's section 4.1, without its robot
// arm): backlash per axis, repeatability per speed, the tilt regression of Eq. 23,
// the pan offset and the tilt-axis offset, measured against reference tags of
// known position seen from a camera of known pose (reference_layout.h).
//
// Procedure (all at options.zoom; "approach" = a first move to an offset point, a
// wait, then the final move at the approach speed, tag_sighting.h):
// 1. Backlash reference: the reference tag whose true tilt is nearest -45 deg (pan
//    and tilt both move its image). Per axis, `backlash_repeats` times: approach the
//    same setting S with a move of that axis alone from below (S - offset) and from
//    above (S + offset). With the axis lagging by half the backlash B behind the
//    direction of its last move (camera/sim/mechanics.h), the tag's apparent
//    direction (reported angles taken as true) is  phi + B/2  from below and
//    phi - B/2  from above, so  B = mean(from below) - mean(from above).
// 2. Repeatability per speed f in `repeatability_speeds`: `repeatability_repeats`
//    approaches of S from (S - travel) in pan and tilt, the final move at speed f;
//    the apparent direction's scatter gives, per axis, the range max - min and the
//    uniform-model range sqrt(12) * sample sigma (the profile's model:
//    camera_profile.h ReadingSigma).
// 3. Eq. 23 and offsets: each reference tag (true tilt in [max_tilt_deg .. -80 deg])
//    is approached from below (both axes, at the approach speed) to the setting
//    predicted with the initial profile; from its pixel and its known direction
//    d (reference_layout.h) the optical axis' true angles (P, T) follow
//    (AxisFromKnownDirection). Pairs (set tilt s, T):  T = s + a s + b - B_tilt/2
//    (Eq. 23 with the approach lag): FitTiltCorrection gives a and b - B_tilt/2.
//    Pairs (set pan p, P):  P - p = o - B_pan/2 + atan2(sin c, cos c sin theta),
//    theta = T + pi/2 (axis_correction.h's collimation), a linear least-squares fit
//    in x = 1/sin(theta) ~ atan2(...)/c gives o and c; when the tags' x spread
//    less than `min_collimation_spread` (all at similar tilts) c keeps the initial
//    profile's value and only o is fitted.
// The result's `axes` has tilt_slope a, tilt_bias b (the fit + B_tilt/2),
// tilt_offset 0, pan_offset o, tilt_axis_offset c.
// Preconditions (PS_CHECK): none beyond options.Check() (returned as an error).
// Errors: a camera error (with the driver's message), no reference tag visible,
// fewer than 3 tags for Eq. 23, all tags at one tilt.
// Not measured: the readout resolution (kept from the initial profile).
#pragma once

#include <string>
#include <vector>

#include "plantshadow/calibrate/reference_layout.h"
#include "plantshadow/calibrate/tag_sighting.h"
#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/geometry/axis_correction.h"

namespace plantshadow {

struct AxisCalibrationOptions {
  double zoom = 7000.0;              // camera steps (about 12 deg wide on the M5525-E)
  double approach_speed = 0.01;      // the scans' approach speed (scan/fine_scan.h)
  double approach_offset_deg = 0.5;  // the first move's offset
  int backlash_repeats = 8;
  std::vector<double> repeatability_speeds = {0.01, 0.25, 0.5, 1.0};
  int repeatability_repeats = 10;
  double repeatability_travel_deg = 2.0;
  double max_tilt_deg = -3.0;        // reference tags above this tilt are not used
  double min_collimation_spread = 0.5;
  Status Check() const;
};

struct RepeatabilityAtSpeed {
  double speed = 0.0;
  int samples = 0;
  double pan_range = 0.0;  // radians, max - min
  double tilt_range = 0.0;
  double pan_uniform_range = 0.0;  // radians, sqrt(12) * sigma
  double tilt_uniform_range = 0.0;
};

struct ReferencePair {
  int tag_id = -1;
  std::string owner;
  PanTilt set;   // the reported setting
  PanTilt axis;  // the optical axis' true angles
};

struct AxisCalibrationResult {
  int reference_tag_id = -1;
  std::string reference_owner;
  double pan_backlash = 0.0;  // radians
  double tilt_backlash = 0.0;
  std::vector<RepeatabilityAtSpeed> repeatability;
  double repeatability_range_at_approach = 0.0;  // radians, mean of pan and tilt uniform ranges
  AxisCorrectionFit tilt_fit;                    // raw Eq. 23 fit (bias includes -B_tilt/2)
  double pan_residual_rms = 0.0;
  bool tilt_axis_offset_fitted = false;
  AxisCorrection axes;
  std::vector<ReferencePair> pairs;
  std::vector<std::string> notes;  // tags skipped and why
  double camera_seconds = 0.0;

  // `profile` with this calibration's axes, backlash and repeatability.
  CameraProfile ApplyTo(CameraProfile profile) const;
};

Result<AxisCalibrationResult> CalibrateAxes(PtzCamera& camera, const AprilTagDetector& detector,
                                            const ReferenceLayout& layout, const CameraProfile& initial,
                                            const AxisCalibrationOptions& options = {});

}  // namespace plantshadow
