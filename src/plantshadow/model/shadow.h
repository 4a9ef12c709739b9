// Shadow: the digital shadow of the plant layout that one capture produced —
// the camera's pose with its covariance, every facility's pose with its σ, and
// what happened to every landmark. Written as layout.json; read by the
// exporters, the flow analysis and the history.
//
// Units: metres and radians inside; layout.json carries degrees where the key
// says `_deg` and millimetres where it says `_mm`, for people who open it.
// Poses are the plant frame P (z up, floor z = 0; docs/frames.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/planar_pose.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

// A facility's base height as measured (survey/mark_height.h), beside the plan's.
struct FacilityHeight {
  double planned_base = 0.0;   // metres, plant z of the base: the floor's planned height + base_height
  double planned_sigma = 0.0;  // of planned_base (floor tolerance or survey, mounting)
  double measured_base = 0.0;  // metres: from the tag's range alone
  double sigma = 0.0;          // of measured_base
  bool off_plan = false;       // |measured - planned| > 3 sqrt(sigma² + planned_sigma²)
};

struct FacilityResult {
  std::string id;
  std::string name;
  std::string kind;
  int tag_id = -1;
  bool found = false;  // false: its measure mark was not seen; the pose is not valid
  PlanarPose plant_from_facility;
  PlanarPose plant_from_marker;
  // Covariance of (x, y, yaw) of plant_from_facility [m², m·rad, rad²].
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  int observations = 0;
  // A joint solve of several cameras (survey/joint_solver.h): the ids of the
  // cameras that measured its mark; empty for a one-camera shadow.
  std::vector<std::string> cameras;
  // Measured when the tag's range was usable; absent when the height was assumed.
  std::optional<FacilityHeight> height;

  double SigmaX() const;
  double SigmaY() const;
  double SigmaYaw() const;
  // sqrt(σx² + σy²): the RMS of the radial XY error.
  double SigmaXy() const;
};

struct LandmarkResult {
  std::string id;
  int tag_id = -1;
  bool found = false;
  bool rejected = false;       // left out of the resection as an outlier
  double residual = 0.0;       // angular residual, radians
  double normalized_residual = 0.0;  // residual / σ
  std::string message;         // why it was rejected, for people
};

// One camera of a joint solve: its id, description, pose and 6x6 covariance
// ([delta_theta left, delta_c], geometry/facility_uncertainty.h).
struct ShadowCamera {
  std::string id;
  std::string camera;
  Rigid3d plant_from_camera;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

struct Shadow {
  std::string plant_name;
  std::string hall_name;
  std::string captured_at;  // ISO 8601 UTC, e.g. 2026-12-12T12:00:00Z
  std::string camera;       // the camera's Describe(), no secrets
  std::string method;       // adjusted | paper
  std::string strategy;     // fast | paper
  double camera_seconds = 0.0;  // scan time on the camera's clock
  Rigid3d plant_from_camera;
  Eigen::Matrix<double, 6, 6> camera_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<FacilityResult> facilities;
  std::vector<LandmarkResult> landmarks;
  // A joint solve: every camera (plant_from_camera above is then the first one's);
  // empty for a one-camera shadow. layout.json writes "cameras" only when not empty.
  std::vector<ShadowCamera> cameras;

  const FacilityResult* FindFacility(const std::string& id) const;
};

// layout.json
std::string ShadowToJson(const Shadow& shadow);
// One landmark's entry, as layout.json and report.json write it: id, tag_id,
// found, rejected, residual_deg, normalized_residual, message.
nlohmann::json LandmarkResultToJson(const LandmarkResult& landmark);
// `source` names the file in error messages.
Result<Shadow> ShadowFromJson(const std::string& text, const std::string& source);

}  // namespace plantshadow
