#include "plantshadow/survey/adjusted_solver.h"

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/flat_marker_yaw.h"
#include "plantshadow/geometry/ranged_mark.h"
#include "plantshadow/geometry/tag_yaw.h"

namespace plantshadow {

Result<CameraSolution> SolveCameraAdjusted(const std::vector<LandmarkObservation>& landmarks,
                                           const AdjustedResectionOptions& options) {
  auto adjusted = SolveAdjustedResection(landmarks, options);
  if (!adjusted.ok()) return adjusted.error();
  CameraSolution out;
  out.camera = {adjusted->plant_from_camera, adjusted->covariance};
  out.residuals = adjusted->residuals;
  out.messages = adjusted->rejection_messages;
  out.report = adjusted->BriefReport();
  return out;
}

Result<double> AdjustedMarkerYaw(const Rigid3d& plant_from_camera, const MarkSighting& sighting, double height) {
  auto flat = FlatMarkerYaw(sighting.corner_bearings_in_camera, plant_from_camera, height, sighting.quad_edge);
  if (flat.ok()) return *flat;
  // A corner ray that misses the plane: the homography still gives the yaw.
  const auto corners = ApriltagCornersInTag(sighting.quad_edge);
  const Eigen::Matrix3d r_pc = plant_from_camera.RotationMatrix();
  auto yaw = MarkerYawFromCorners({corners.begin(), corners.end()},
                                  {sighting.corners_px.begin(), sighting.corners_px.end()}, sighting.intrinsics,
                                  sighting.optical_axis, r_pc);
  if (!yaw.ok()) return yaw.error();
  return YawOf(r_pc * sighting.camera_from_view * yaw->view.view_from_marker.RotationMatrix());
}

namespace {

// The mark from its range and the plan's height (geometry/ranged_mark.h), then its
// yaw at the height found, then the facility.
Result<FacilityEstimate> LocateRangedFacility(const CameraPoseWithCovariance& camera, const MarkSighting& sighting,
                                              const MarkerMounting& mounting, const std::string& what) {
  auto mark = MarkFromRangeAndPrior(camera, ToRangedMarkInput(sighting));
  if (!mark.ok()) return mark.error().WithContext(what);
  auto yaw = AdjustedMarkerYaw(camera.plant_from_camera, sighting, mark->planar.position.z());
  if (!yaw.ok()) return yaw.error().WithContext(what + ": marker yaw");
  PlanarEstimate marker = mark->planar;
  marker.yaw = WrapAngle(*yaw);
  marker.sigma_z = mark->SigmaZ();
  auto out = FacilityFromMarkerEstimate(marker, mounting);
  if (out.ok()) out->facility.sigma_z = marker.sigma_z;
  return out;
}

}  // namespace

Result<FacilityEstimate> LocateFacilityAdjusted(const CameraPoseWithCovariance& camera, const MarkSighting& sighting,
                                                const MarkerMounting& mounting, const std::string& what) {
  if (sighting.height) return LocateRangedFacility(camera, sighting, mounting, what);
  const double height = mounting.facility_from_marker.position.z();
  auto yaw = AdjustedMarkerYaw(camera.plant_from_camera, sighting, height);
  if (!yaw.ok()) return yaw.error().WithContext(what + ": marker yaw");
  return FacilityPoseWithCovariance(camera, ToMarkerSighting(sighting, height, *yaw), mounting);
}

Result<CameraSolution> AdjustedSolver::SolveCamera(const std::vector<LandmarkObservation>& landmarks) {
  auto solution = SolveCameraAdjusted(landmarks, options_);
  if (solution.ok()) camera_ = solution->camera;
  return solution;
}

Result<FacilityEstimate> AdjustedSolver::LocateFacility(const MarkSighting& sighting, const MarkerMounting& mounting,
                                                        const std::string& what) const {
  PS_CHECK(camera_.has_value(), "AdjustedSolver::LocateFacility before a successful SolveCamera");
  return LocateFacilityAdjusted(*camera_, sighting, mounting, what);
}

}  // namespace plantshadow
