// CameraProfile: what plantshadow knows of one camera's optics and mechanics —
// the zoom -> intrinsics model, the axis correction (Eq. 23, offsets, the
// tilt-axis offset), the backlash of each axis and the repeatability at the
// approach speed. Written by `plantshadow calibrate`, read by `capture`.
//
// The default (DefaultCameraProfile) is the paper's published calibration of
// the Axis M5525-E (Hermann et al. 2023, section 4.1: Eq. 23, tilt-axis offset
// 0.06 deg, pan backlash 0.04 deg, 0.02 deg repeatability range at 1 % speed,
// 0.01 deg readout) with the datasheet field of view; the paper gives no tilt
// backlash, so the default has none — a calibration measures it.
//
// YAML (angles in degrees, keys say so; docs/cameras.md):
//   model: Axis M5525-E
//   zoom: {hfov_wide_deg: 59.2, hfov_tele_deg: 6.0, width: 1920, height: 1080, min_zoom: 1, max_zoom: 9999}
//     or zoom: {table: [{zoom, fx, fy, cx, cy, k1, k2}, ...], width: 1920, height: 1080}
//   axes: {tilt_slope, tilt_bias_deg, tilt_offset_deg, pan_offset_deg, tilt_axis_offset_deg}
//   backlash: {pan_deg, tilt_deg}
//   repeatability: {range_at_approach_speed_deg, readout_resolution_deg}
//   motion: {start_latency_s, start_latency_median_s}   (optional: measured by calibrate)
//   response: srgb | linear | gamma <g> | {table: [256 linear values, one per code]}
//     (the camera response the detector linearises with before its sub-pixel
//     edge fit, vision/camera_response.h; default srgb, what IP cameras deliver)
//
// The motion-start latency is the longest time measured from sending a move to the
// first position reading that showed motion (wall seconds, the command's and the
// reading's round trips included). The drivers wait that long for a move to begin
// before they count readings as rest (rest_wait.h): MotionStartTimeout.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "plantshadow/camera/zoom_model.h"
#include "plantshadow/core/error.h"
#include "plantshadow/geometry/axis_correction.h"
#include "plantshadow/vision/camera_response.h"

namespace plantshadow {

struct CameraProfile {
  std::string model = "Axis M5525-E";
  ZoomModel zoom = ZoomModel::AxisM5525E();
  AxisCorrection axes = AxisCorrection::Paper();
  double pan_backlash = 0.0;   // radians between the two directions
  double tilt_backlash = 0.0;
  double repeatability_range = 0.0;  // radians, at the approach speed
  double readout_resolution = 0.0;   // radians
  // Seconds from a move command to the first reading that shows motion: the
  // largest and the median measured (calibrate); unset if never measured.
  std::optional<double> motion_start_latency_s;
  std::optional<double> motion_start_latency_median_s;
  CameraResponse response = CameraResponse::Srgb();

  // The correction for readings taken after a move toward increasing pan and
  // tilt (the scan's approach): the axes lag by half their backlash.
  AxisCorrection ApproachCorrection() const;
  // σ of one reading: the uniform repeatability range and readout step, sqrt((R² + q²) / 12).
  double ReadingSigma() const;
  Status Check() const;
};

CameraProfile DefaultCameraProfile();

// The drivers' longest wait for a commanded move to begin: twice the profile's
// measured latency plus 0.25 s (jitter of the camera, the network and a loaded
// host), or
// `unmeasured_s` (the drivers' default, 2 s) when the profile has none.
double MotionStartTimeout(const CameraProfile& profile, double unmeasured_s);
// Longest latency a profile may state (a camera that takes longer is broken).
inline constexpr double kMaxMotionStartLatencyS = 30.0;

Result<CameraProfile> ParseCameraProfileYaml(const std::string& text, const std::string& source);
Result<CameraProfile> LoadCameraProfile(const std::filesystem::path& path);
std::string ToCameraProfileYaml(const CameraProfile& profile);
Status SaveCameraProfile(const std::filesystem::path& path, const CameraProfile& profile);

}  // namespace plantshadow
