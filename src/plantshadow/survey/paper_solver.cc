#include "plantshadow/survey/paper_solver.h"

#include "plantshadow/geometry/facility_pose.h"
#include "plantshadow/geometry/tag_yaw.h"
#include "plantshadow/survey/adjusted_solver.h"

namespace plantshadow {

Result<PaperCamera> SolvePaperCamera(const std::vector<LandmarkObservation>& landmarks) {
  std::vector<LandmarkBearing> bearings;
  std::vector<Eigen::Vector3d> positions;
  for (const auto& l : landmarks) {
    bearings.push_back({l.id, l.position_in_plant, l.bearing_in_camera});
    positions.push_back(l.position_in_plant);
  }
  auto donner = SolveDonnerResection(bearings);
  if (!donner.ok()) return donner.error().WithContext("paper method, Donner resection");
  auto base = BasePlaneFromLandmarks(donner->plant_from_camera_sim3, positions);
  if (!base.ok()) return base.error().WithContext("paper method, base plane");
  return PaperCamera{*donner, *base};
}

Result<PlanarPose> PaperMarkerPose(const PaperCamera& camera, const MarkSighting& sighting, double height,
                                   const std::string& what) {
  const auto corners = ApriltagCornersInTag(sighting.quad_edge);
  auto yaw = MarkerYawFromCorners({corners.begin(), corners.end()},
                                  {sighting.corners_px.begin(), sighting.corners_px.end()}, sighting.intrinsics,
                                  sighting.optical_axis, camera.resection.plant_from_camera.RotationMatrix());
  if (!yaw.ok()) return yaw.error().WithContext(what + ": marker yaw");
  auto mark = IntersectPaper(camera.resection.plant_from_camera_sim3, camera.base, sighting.bearing_in_camera, height,
                             what);
  if (!mark.ok()) return mark.error();
  return PlanarPose{mark->x_in_plant, yaw->paper_yaw};
}

Result<CameraSolution> PaperSolver::SolveCamera(const std::vector<LandmarkObservation>& landmarks) {
  // Residuals, rejections and covariance: the adjusted chain's (see header).
  auto solution = SolveCameraAdjusted(landmarks, options_);
  if (!solution.ok()) return solution.error();
  // A landmark the test rejected is not used (the adjusted chain keeps at least 3).
  std::vector<LandmarkObservation> kept;
  for (size_t i = 0; i < landmarks.size(); ++i)
    if (!solution->residuals[i].rejected()) kept.push_back(landmarks[i]);
  auto paper = SolvePaperCamera(kept);
  if (!paper.ok()) return paper.error();
  paper_ = *paper;
  solution->camera.plant_from_camera = paper_->resection.plant_from_camera;
  camera_ = solution->camera;
  return solution;
}

Result<FacilityEstimate> PaperSolver::LocateFacility(const MarkSighting& sighting, const MarkerMounting& mounting,
                                                     const std::string& what) const {
  PS_CHECK(paper_.has_value(), "PaperSolver::LocateFacility before a successful SolveCamera");
  // The paper assumes the planned height (it measures none).
  const double height = sighting.height ? sighting.height->planned : mounting.facility_from_marker.position.z();
  auto marker = PaperMarkerPose(*paper_, sighting, height, what);
  if (!marker.ok()) return marker.error();
  // The covariance propagated at the paper's values (the paper gives none).
  auto est = FacilityPoseWithCovariance(camera_, ToMarkerSighting(sighting, height, marker->yaw), mounting);
  if (!est.ok()) return est.error();
  const PlanarPose facility = FacilityPoseFromMarkerEq22(*marker, mounting.facility_from_marker);
  est->marker.position = marker->position;
  est->marker.yaw = marker->yaw;
  est->facility.position = facility.position;
  est->facility.yaw = facility.yaw;
  return est;
}

}  // namespace plantshadow
