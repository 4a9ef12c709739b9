// Capture: the steps of one capture of a plant — scan with a camera, solve —
// and its output folder. capture/session.h runs them as one session (camera
// source, checkpoints, resume, history); the camera behind the PtzCamera
// interface may be the virtual one or a real driver, and the code below never
// learns which.
//
// WriteCaptureOutputs writes the capture's files and every export format
// (export/exporter.h) as one set (export/output_set.h: a new generation folder,
// switched to by one rename; core/output_folder.h):
//   plant.yaml (the plant file used), observations.json, layout.json,
//   report.json, plan.svg, facilities.csv, layout.aml + dae/, layout.glb,
//   Nav2 map/costmap/keepout, stations.yaml + stations.lif.json
// Everything is computed before the first file is written, so a capture that
// fails (camera error, too few landmarks) leaves an earlier shadow untouched.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/camera/factory/camera_factory.h"
#include "plantshadow/plant/plant.h"
#include "plantshadow/model/observations.h"
#include "plantshadow/scan/scan.h"
#include "plantshadow/survey/solve.h"
#include "plantshadow/vision/apriltag_detector.h"

namespace plantshadow {

struct CaptureOptions {
  ScanStrategy strategy = ScanStrategy::kFast;
  SolveMethod method = SolveMethod::kAdjusted;
  std::optional<unsigned> seed;          // the virtual camera's seed (default: the plant file's)
  std::optional<CameraProfile> profile;  // default: DefaultCameraProfile()
  ProgressFn progress;
};

// The scan of a capture as its options set it up: the camera profile in force
// and the scan options (strategy defaults, the profile's reading noise, the
// seed). RunCapture and every watch pass scan with the same.
struct ScanSetup {
  CameraProfile profile;
  ScanOptions scan;
  ScanContext Context(PtzCamera& camera, AprilTagDetector& detector, const Plant& plant,
                      const ProgressFn& progress) const {
    return ScanContext{camera, detector, profile.zoom, profile.ApproachCorrection(), plant, progress};
  }
};
Result<ScanSetup> PrepareScan(const Plant& plant, const CaptureOptions& options);

// The detector every command that scans a plant uses: the plant file's tag
// family (markers.family) with that family's default error bits
// (DefaultErrorBits, vision/tag_family.h: 2 where the decode table is small, as
// for tag36h11 and tagStandard41h12; 1 for tagStandard52h13), and the camera
// profile's response for the sub-pixel edge fit.
AprilTagDetectorOptions DetectorOptionsFor(const Plant& plant, const CameraProfile& profile);

struct CaptureResult {
  Observations observations;
  Solution solution;
  std::string report_json;
};

// Scans with `camera` and solves.
Result<CaptureResult> RunCapture(const Plant& plant, PtzCamera& camera, AprilTagDetector& detector,
                                 const CaptureOptions& options);

// The same capture from `*state` (scan/scan.h ScanState; a fresh one starts from
// the beginning), with `checkpoint` called after every stage and every fine view
// of the scan; after an error `*state` holds what was measured so far, for
// `capture --resume` (resume.h). Errors of the camera come back with the
// driver's message (camera, step, last reply) prefixed by "capture with
// <Describe()>: ".
Result<CaptureResult> RunCapture(const Plant& plant, PtzCamera& camera, AprilTagDetector& detector,
                                 const CaptureOptions& options, ScanState* state,
                                 const ScanCheckpointFn& checkpoint);

// Re-solves recorded observations (`plantshadow solve`).
Result<CaptureResult> SolveRecorded(const Plant& plant, const Observations& observations, SolveMethod method);

// `model_dir`: where the plant file's relative model files are (its folder).
Status WriteCaptureOutputs(const std::filesystem::path& dir, const std::string& plant_yaml,
                           const Plant& plant, const CaptureResult& capture,
                           const std::filesystem::path& model_dir);

// Now in ISO 8601 UTC, e.g. 2026-12-12T12:00:00Z.
std::string UtcTimestamp();

}  // namespace plantshadow
