// Observations: everything one scan measured, as observations.json
// (docs/observations.md). Enough for `plantshadow solve` to reproduce the
// capture's result exactly: the raw camera readings, the tags' pixel corners,
// the intrinsics and the axis correction that were in force.
//
// No secrets: `camera` is the driver's Describe() (user and host, never a
// password).
#pragma once

#include <array>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/axis_correction.h"
#include "plantshadow/geometry/bearing.h"

namespace plantshadow {

// Which stage of the scan made a sighting: the rough scan's glance (direction
// only) or the fine scan's centred measurement (what the survey solves from).
enum class ScanPhase { kRough, kFine };

const char* ToString(ScanPhase phase);  // "rough" | "fine", as observations.json writes it

struct TagObservation {
  // The camera that made the sighting (Observations::camera_id of its unit; "" for
  // the one camera of a `camera:` plant). Set on reading; a unit holds one camera.
  std::string camera_id;
  int tag_id = -1;
  std::string family;
  ScanPhase phase = ScanPhase::kFine;
  PanTilt reported;           // the camera's reading for the frame, radians
  double zoom = 1.0;          // camera steps
  Intrinsics intrinsics;      // at that zoom
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // pixels (vision/apriltag_detector.h)
  std::array<Eigen::Vector2d, 4> corners{};         // pixels, detector corner order
  double decision_margin = 0.0;
  double camera_time = 0.0;   // seconds on the camera's clock
};

// One camera's capture: the unit of work of a multi-camera plant (plant file +
// camera id -> observations.json) that a joint solve (survey/joint_solver.h)
// consumes with the other cameras' units.
struct Observations {
  std::string plant_name;
  // The plant file's camera id (plant/cameras.h); "" for a one-camera plant.
  // observations.json writes it as "camera_id" only when it is not empty.
  std::string camera_id;
  std::string camera;           // Describe(), no secrets
  std::string strategy;         // fast | paper
  std::string clock;            // virtual | wall
  unsigned seed = 0;            // the virtual camera's seed (0 for a real camera)
  AxisCorrection axis_correction;   // applied to `reported` to get true angles
  double angular_sigma = 0.0;   // radians: pan/tilt noise of one fine observation
  double pixel_sigma = 0.0;     // pixels: corner noise
  double rough_scan_seconds = 0.0;
  double fine_scan_seconds = 0.0;
  std::vector<TagObservation> tags;  // fine observations (and rough ones, ScanPhase::kRough)
  std::vector<int> unknown_tags;     // seen but in no list of the plant
  std::vector<int> missing_tags;     // expected but never seen
  // Of the missing tags, those hidden from the camera at the planned layout
  // (plant/line_of_sight.h): not searched for by the rough scan (scan.h).
  std::vector<int> hidden_tags;

  double TotalSeconds() const { return rough_scan_seconds + fine_scan_seconds; }
  // The tags with a fine observation: the markers the capture measured.
  std::set<int> FineTagIds() const;
  // Fine-scan time per measured marker, as the paper counts it (Figure 15b); 0 if none.
  double FineSecondsPerMarker() const;
};

std::string ObservationsToJson(const Observations& obs);
Result<Observations> ObservationsFromJson(const std::string& text, const std::string& source);

}  // namespace plantshadow
