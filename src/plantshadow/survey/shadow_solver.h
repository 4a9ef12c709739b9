// ShadowSolver: one chain from the landmarks' and the measure marks' bearings to
// the camera pose and the facility poses, in two steps that a caller (SolveShadow,
// the benchmarks) runs in order:
//
//   1. SolveCamera(landmarks): the camera pose plant_from_camera with its 6x6
//      covariance (geometry/facility_uncertainty.h: [delta_theta left, delta_c]),
//      one residual per landmark (input order) with its typed rejection, and the
//      messages a person should read. Stores what step 2 needs.
//   2. LocateFacility(sighting, mounting): one facility's planar pose with its
//      (x, y, yaw) covariance from one sighting of its measure mark, at the
//      camera of the last successful SolveCamera (PS_CHECK: step 1 ran).
//
// Implementations, one per file, each with its steps also callable on their own:
//   AdjustedSolver (adjusted_solver.h): joint robust resection, direct
//     ray-plane intersection, flat-marker yaw, first-order covariance.
//   PaperSolver (paper_solver.h): Hermann et al. 2023: Donner resection
//     (Eq. 2-6), base plane and intersection (Eq. 7-12), homography yaw
//     (Eq. 18-19), Eq. 22.
// Inputs are geometry only (no observation records, no plant): bearings are true
// bearings in the camera frame C, angles in radians, lengths in metres.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/adjusted_resection.h"
#include "plantshadow/geometry/bearing.h"
#include "plantshadow/geometry/facility_uncertainty.h"
#include "plantshadow/geometry/ranged_mark.h"

namespace plantshadow {

enum class SolveMethod { kAdjusted, kPaper };
const char* ToString(SolveMethod method);
Result<SolveMethod> ParseSolveMethod(const std::string& name);

struct CameraSolution {
  CameraPoseWithCovariance camera;          // covariance zero where the chain gives none
  std::vector<LandmarkResidual> residuals;  // one per input landmark, input order
  std::vector<std::string> messages;        // rejected landmarks, in the order rejected
  std::string report;                       // the resection's brief report
};

// What the chain knows of a mark's height (survey/mark_height.h): the plan's
// height with its σ (the floor, the base, the mounting) and, when measured, the
// range along the ray.
struct MarkHeight {
  double planned = 0.0;                  // z_p, plant metres
  std::optional<double> sigma_planned;   // nullopt: not used (the range alone)
  std::optional<double> range;           // metres
  double sigma_range = 0.0;
};

// One fine sighting of a facility's measure mark.
struct MarkSighting {
  Eigen::Vector3d bearing_in_camera = Eigen::Vector3d::UnitZ();  // of the tag centre, unit
  double sigma_pan = 0.0;   // angular σ of that bearing along pan (radians)
  double sigma_tilt = 0.0;  // and along tilt
  // The four corners (libapriltag's order, geometry/tag_yaw.h): their bearings
  // in C, and their raw pixels (distortion removed with `intrinsics`).
  std::array<Eigen::Vector3d, 4> corner_bearings_in_camera{};
  std::array<Eigen::Vector2d, 4> corners_px{};
  Intrinsics intrinsics;
  PanTilt optical_axis;  // the true pan/tilt of the view's optical axis
  Eigen::Matrix3d camera_from_view = Eigen::Matrix3d::Identity();  // the true view rotation
  double quad_edge = 0.0;         // the tag's quad edge, metres
  double sigma_marker_yaw = 0.0;  // σ of the yaw measurement from the corners, radians
  // Absent: the mark lies at the mounting's z (facility_from_marker.position.z()),
  // exactly (the chain as it was before heights were measured).
  std::optional<MarkHeight> height;
};

// The sighting as geometry/facility_uncertainty.h takes it, with the marker's
// height and its yaw as a chain measured it.
MarkerSighting ToMarkerSighting(const MarkSighting& sighting, double height, double yaw);

// The sighting as geometry/ranged_mark.h takes it: its bearing with σ, its
// height's range and the plan's height as the prior (none where sigma_planned
// is nullopt), its yaw σ. Precondition: sighting.height is set.
RangedMarkInput ToRangedMarkInput(const MarkSighting& sighting);

class ShadowSolver {
 public:
  virtual ~ShadowSolver() = default;
  virtual SolveMethod method() const = 0;
  virtual Result<CameraSolution> SolveCamera(const std::vector<LandmarkObservation>& landmarks) = 0;
  // `what` names the facility in error messages.
  virtual Result<FacilityEstimate> LocateFacility(const MarkSighting& sighting, const MarkerMounting& mounting,
                                                  const std::string& what) const = 0;
};

std::unique_ptr<ShadowSolver> MakeShadowSolver(SolveMethod method, const AdjustedResectionOptions& resection = {});

}  // namespace plantshadow
