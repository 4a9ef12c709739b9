#include "plantshadow/survey/solve.h"

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <sstream>

#include "plantshadow/core/units.h"
#include "plantshadow/model/truth_shadow.h"
#include "plantshadow/model/view_geometry.h"
#include "plantshadow/survey/mark_height.h"

namespace plantshadow {
namespace {

// One fine sighting turned into geometry.
struct Sighting {
  const TagObservation* obs = nullptr;
  Eigen::Vector3d bearing;  // true, in C
  double sigma = 0.0;       // angular, radians
};
using SightingsByTag = std::map<int, std::vector<Sighting>>;

double SightingSigma(const Observations& o, const TagObservation& t) {
  const double pixel = o.pixel_sigma / t.intrinsics.fx;
  return std::sqrt(o.angular_sigma * o.angular_sigma + pixel * pixel);
}

// Yaw σ of a homography from four corners with pixel noise σ_px: the rotation of
// a square of edge e px from corner displacements, σ_px / (e / sqrt(2)) / sqrt(4).
double HomographyYawSigma(const TagObservation& t, double pixel_sigma) {
  double edge = 0.0;
  for (int i = 0; i < 4; ++i) edge += (t.corners[(i + 1) % 4] - t.corners[i]).norm() / 4.0;
  return edge > 0 ? pixel_sigma * std::sqrt(2.0) / (2.0 * edge) : 0.0;
}

Status CheckInputs(const Observations& observations, const SolveOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  PS_RETURN_IF_ERROR(observations.axis_correction.Check());
  if (!(observations.angular_sigma > 0.0))
    return MakeError(ErrorCode::kInvalidArgument, "observations: angular_sigma_deg must be > 0");
  return Status::Ok();
}

// The fine sightings of every tag, with their true bearings.
Result<SightingsByTag> FineSightings(const Observations& observations) {
  SightingsByTag by_tag;
  for (const TagObservation& t : observations.tags) {
    if (t.phase != ScanPhase::kFine) continue;
    PS_RETURN_IF_ERROR(t.intrinsics.Check());
    Sighting s;
    s.obs = &t;
    s.bearing = TrueBearingOfPixel(observations.axis_correction, t.reported, t.intrinsics, t.centre);
    s.sigma = SightingSigma(observations, t);
    by_tag[t.tag_id].push_back(s);
  }
  return by_tag;
}

// One averaged bearing per seen landmark; `not_seen` names the others.
std::vector<LandmarkObservation> LandmarkBearings(const Plant& plant, const SightingsByTag& by_tag,
                                                  std::vector<std::string>* not_seen) {
  std::vector<LandmarkObservation> out;
  for (const Landmark& l : plant.landmarks) {
    auto it = by_tag.find(l.tag_id);
    if (it == by_tag.end()) {
      not_seen->push_back(l.id + " (tag " + std::to_string(l.tag_id) + ")");
      continue;
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    double sigma2 = 0.0;
    for (const Sighting& s : it->second) {
      mean += s.bearing;
      sigma2 += s.sigma * s.sigma;
    }
    const double n = static_cast<double>(it->second.size());
    LandmarkObservation lo;
    lo.id = l.id;
    lo.tag_id = l.tag_id;
    lo.position_in_plant = l.position;
    lo.survey_sigma = Eigen::Vector3d::Constant(l.survey_sigma);
    lo.bearing_in_camera = mean.normalized();
    lo.sigma_pan = lo.sigma_tilt = std::sqrt(sigma2 / n) / std::sqrt(n);
    out.push_back(lo);
  }
  return out;
}

Error TooFewLandmarks(const Plant& plant, size_t seen, const std::vector<std::string>& not_seen) {
  std::ostringstream msg;
  msg << "only " << seen << " of " << plant.landmarks.size()
      << " landmarks were seen; at least 3 are needed for the camera pose. Not seen:";
  for (const auto& s : not_seen) msg << " " << s << ";";
  return MakeError(ErrorCode::kDegenerate, msg.str());
}

// The camera, its landmarks (seen ones with their residual and typed rejection,
// then the unseen ones) and the messages about them.
void RecordCamera(const Plant& plant, const SightingsByTag& by_tag, const CameraSolution& camera,
                  const std::vector<std::string>& not_seen, Solution* solution) {
  Shadow& shadow = solution->shadow;
  shadow.plant_from_camera = camera.camera.plant_from_camera;
  shadow.camera_covariance = camera.camera.covariance;
  solution->resection_report = camera.report;
  for (const auto& s : not_seen) solution->messages.push_back("landmark " + s + " was not seen");
  for (const auto& m : camera.messages) solution->messages.push_back(m);
  for (const LandmarkResidual& r : camera.residuals) {
    LandmarkResult lr;
    lr.id = r.id;
    lr.tag_id = r.tag_id;
    lr.found = true;
    lr.rejected = r.rejected();
    lr.residual = r.angle_to_survey;
    lr.normalized_residual = r.normalised;
    lr.message = RejectionMessage(r);
    shadow.landmarks.push_back(lr);
  }
  for (const Landmark& l : plant.landmarks) {
    if (by_tag.count(l.tag_id)) continue;
    LandmarkResult lr;
    lr.id = l.id;
    lr.tag_id = l.tag_id;
    lr.message = "not seen";
    shadow.landmarks.push_back(lr);
  }
}

// What SolveFacility needs besides the facility and its sightings.
struct FacilityContext {
  const Plant& plant;
  const Observations& observations;
  const ShadowSolver& solver;
  const CameraPoseWithCovariance& camera;
  const SolveOptions& options;
  const PrintScaleCalibration& print_scale;
  bool measure = false;  // the adjusted chain with HeightMode::kMeasured
};

// The plan's height of the mark seen along `bearing`: the floor's (plant/floor.h)
// where the ray meets the mark's nominal height, the base, the mounting; its σ.
std::pair<double, double> PlannedMarkHeight(const FacilityContext& c, const Facility& f,
                                            const Eigen::Vector3d& bearing) {
  const double above_floor = f.base_height + f.facility_from_marker.position.z();
  const Rigid3d& pose = c.camera.plant_from_camera;
  const Eigen::Vector3d w = pose.RotationMatrix() * bearing;
  Eigen::Vector2d xy = pose.translation.head<2>();
  if (std::abs(w.z()) > 1e-9) xy += ((above_floor - pose.translation.z()) / w.z()) * w.head<2>();
  const FloorHeightPrior floor = c.plant.floor.PriorAt(xy.x(), xy.y());
  return {floor.height + above_floor, std::hypot(floor.sigma, f.mounting_sigma_position)};
}

// The measured range of one sighting's quad, or nullopt (with a message) when the quad is not square.
std::optional<MarkRange> SightingRange(const FacilityContext& c, const Facility& f, const TagObservation& t,
                                       std::vector<std::string>* messages) {
  auto quad = TagRangeOf(c.observations, t, c.camera.plant_from_camera.RotationMatrix(), Eigen::Vector3d::UnitZ(),
                         c.plant.markers.QuadEdge(), c.options.min_corner_sigma_px);
  if (!quad.ok() || !QuadIsSquare(*quad)) {
    messages->push_back("facility " + f.id + ": the quad of tag " + std::to_string(f.tag_id) +
                        " is not square (a corner off or the tag partly hidden); its height is the plan's");
    return std::nullopt;
  }
  return ScaledRange(*quad, c.print_scale, c.plant.markers.print_scale_sigma);
}

// The heights of every sighting; the facility's measured base height against the plan.
std::optional<FacilityHeight> MeasureHeights(const FacilityContext& c, const Facility& f,
                                             std::vector<MarkSighting>* sightings, std::vector<std::string>* messages) {
  double info = 0.0, sum = 0.0, planned = 0.0, planned_sigma = 0.0;
  for (MarkSighting& m : *sightings) {
    if (!m.height->range) continue;
    RangedMarkInput in = ToRangedMarkInput(m);
    in.sigma_prior_height.reset();  // the range alone: it is held against the plan below
    auto alone = MarkFromRangeAndPrior(c.camera, in);
    if (!alone.ok()) {
      m.height->range.reset();
      continue;
    }
    const double var = std::max(alone->covariance_xyz(2, 2), 1e-12);
    info += 1.0 / var;
    sum += alone->planar.position.z() / var;
    planned = m.height->planned;
    planned_sigma = *m.height->sigma_planned;
  }
  if (info == 0.0) return std::nullopt;
  const HeightCheck check = CheckHeight(sum / info, std::sqrt(1.0 / info), planned, planned_sigma);
  FacilityHeight h;
  const double mount = f.facility_from_marker.position.z();
  h.planned_base = planned - mount;
  h.planned_sigma = planned_sigma;
  h.measured_base = sum / info - mount;
  h.sigma = std::sqrt(1.0 / info);
  h.off_plan = check.off_plan;
  if (check.off_plan) {
    // A plinth, a pallet, a mark on the wrong surface: the plan's height would pull the mark wrong.
    messages->push_back(HeightMessage(f.id, check) + "; its position uses the measured height");
    for (MarkSighting& m : *sightings)
      if (m.height->range) m.height->sigma_planned.reset();
  }
  return h;
}

// One facility from all sightings of its mark, combined by their information.
Result<FacilityResult> SolveFacility(const FacilityContext& c, const Facility& f, const std::vector<Sighting>& sightings,
                                     std::vector<std::string>* messages) {
  MarkerMounting mounting;
  mounting.facility_from_marker = f.facility_from_marker;
  mounting.sigma_position = f.mounting_sigma_position;
  mounting.sigma_yaw = f.mounting_sigma_yaw;
  std::vector<MarkSighting> marks;
  for (const Sighting& s : sightings) {
    MarkSighting m = MarkSightingOf(c.observations, *s.obs, c.plant.markers.QuadEdge());
    const auto [planned, sigma] = PlannedMarkHeight(c, f, m.bearing_in_camera);
    m.height = MarkHeight{planned, c.measure ? sigma : 0.0, std::nullopt, 0.0};
    if (c.measure) {
      if (auto range = SightingRange(c, f, *s.obs, messages)) {
        m.height->range = range->range;
        m.height->sigma_range = range->sigma;
      }
    }
    marks.push_back(m);
  }
  std::optional<FacilityHeight> height;
  if (c.measure) height = MeasureHeights(c, f, &marks, messages);
  std::vector<PlanarEstimate> markers;
  std::vector<PlanarEstimate> facilities;
  for (const MarkSighting& m : marks) {
    auto est = c.solver.LocateFacility(m, mounting, f.id);
    if (!est.ok()) return est.error().WithContext("facility " + f.id + " tag " + std::to_string(f.tag_id));
    markers.push_back(est->marker);
    facilities.push_back(est->facility);
  }
  const PlanarEstimate marker = CombinePlanarEstimates(markers);
  const PlanarEstimate facility = CombinePlanarEstimates(facilities);
  FacilityResult fr = FacilityEntry(f);
  fr.found = true;
  fr.observations = static_cast<int>(sightings.size());
  fr.plant_from_marker = {marker.position, marker.yaw};
  fr.plant_from_facility = {facility.position, facility.yaw};
  fr.covariance = facility.covariance;
  fr.height = height;
  return fr;
}

// The batch's print scale from the landmarks' quads at the solved camera.
PrintScaleCalibration PrintScaleFromLandmarks(const Plant& plant, const SightingsByTag& by_tag,
                                              const Observations& observations, const CameraSolution& camera,
                                              const SolveOptions& options) {
  std::vector<LandmarkRange> ranges;
  const Rigid3d& pose = camera.camera.plant_from_camera;
  for (const Landmark& l : plant.landmarks) {
    auto it = by_tag.find(l.tag_id);
    if (it == by_tag.end()) continue;
    bool rejected = false;
    for (const LandmarkResidual& r : camera.residuals) rejected = rejected || (r.tag_id == l.tag_id && r.rejected());
    if (rejected) continue;
    for (const Sighting& s : it->second) {
      auto quad = TagRangeOf(observations, *s.obs, pose.RotationMatrix(), l.plant_from_tag_rotation.col(2),
                             plant.markers.QuadEdge(), options.min_corner_sigma_px);
      if (!quad.ok()) continue;
      ranges.push_back({l.id, *quad, (l.position - pose.translation).norm(), l.survey_sigma});
    }
  }
  return CalibratePrintScale(ranges, plant.markers.print_scale_sigma);
}

FacilityResult NotSeen(const Facility& f, std::vector<std::string>* messages) {
  messages->push_back("facility " + f.id + " (" + f.name + "): its tag " + std::to_string(f.tag_id) +
                      " was not seen; no pose");
  return FacilityEntry(f);
}

}  // namespace

MarkSighting MarkSightingOf(const Observations& observations, const TagObservation& t, double quad_edge) {
  const AxisCorrection& axes = observations.axis_correction;
  MarkSighting m;
  m.bearing_in_camera = TrueBearingOfPixel(axes, t.reported, t.intrinsics, t.centre);
  m.sigma_pan = m.sigma_tilt = SightingSigma(observations, t);
  for (size_t c = 0; c < 4; ++c)
    m.corner_bearings_in_camera[c] = TrueBearingOfPixel(axes, t.reported, t.intrinsics, t.corners[c]);
  m.corners_px = t.corners;
  m.intrinsics = t.intrinsics;
  m.optical_axis = axes.TrueFromReported(t.reported);
  m.camera_from_view = TrueCameraFromView(axes, t.reported);
  m.quad_edge = quad_edge;
  m.sigma_marker_yaw = HomographyYawSigma(t, observations.pixel_sigma);
  return m;
}

const char* ToString(HeightMode mode) { return mode == HeightMode::kMeasured ? "measured" : "assumed"; }

Status SolveOptions::Check() const {
  if (!(min_corner_sigma_px >= 0.0) || !std::isfinite(min_corner_sigma_px))
    return MakeError(ErrorCode::kInvalidArgument, "solve: min_corner_sigma_px must be finite and >= 0");
  return resection.Check();
}

Result<Solution> SolveShadow(const Plant& plant, const Observations& observations, const SolveOptions& options) {
  PS_RETURN_IF_ERROR(CheckInputs(observations, options));
  auto by_tag = FineSightings(observations);
  if (!by_tag.ok()) return by_tag.error();
  std::vector<std::string> not_seen;
  const std::vector<LandmarkObservation> landmarks = LandmarkBearings(plant, *by_tag, &not_seen);
  if (landmarks.size() < 3) return TooFewLandmarks(plant, landmarks.size(), not_seen);

  const std::unique_ptr<ShadowSolver> solver = MakeShadowSolver(options.method, options.resection);
  auto camera = solver->SolveCamera(landmarks);
  if (!camera.ok()) return camera.error().WithContext("camera pose");

  Solution solution;
  Shadow& shadow = solution.shadow;
  shadow.plant_name = plant.name;
  shadow.hall_name = plant.hall_name;
  shadow.camera = observations.camera;
  shadow.method = ToString(solver->method());
  shadow.strategy = observations.strategy;
  shadow.camera_seconds = observations.TotalSeconds();
  RecordCamera(plant, *by_tag, *camera, not_seen, &solution);

  const bool measure = options.height == HeightMode::kMeasured && options.method == SolveMethod::kAdjusted;
  PrintScaleCalibration print_scale;
  if (measure) {
    print_scale = PrintScaleFromLandmarks(plant, *by_tag, observations, *camera, options);
    for (const auto& m : print_scale.messages) solution.messages.push_back(m);
  }
  const FacilityContext context{plant, observations, *solver, camera->camera, options, print_scale, measure};
  for (const Facility& f : plant.facilities) {
    auto it = by_tag->find(f.tag_id);
    if (it == by_tag->end()) {
      shadow.facilities.push_back(NotSeen(f, &solution.messages));
      continue;
    }
    auto located = SolveFacility(context, f, it->second, &solution.messages);
    if (!located.ok()) return located.error();
    shadow.facilities.push_back(*located);
  }
  return solution;
}

PlanarEstimate CombinePlanarEstimates(const std::vector<PlanarEstimate>& estimates) {
  if (estimates.size() == 1) return estimates[0];
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  const double yaw0 = estimates[0].yaw;
  double z = 0.0;
  for (const auto& e : estimates) {
    const Eigen::Matrix3d w = e.covariance.inverse();
    const Eigen::Vector3d v(e.position.x(), e.position.y(), yaw0 + WrapAngle(e.yaw - yaw0));
    info += w;
    weighted += w * v;
    z += e.position.z() / static_cast<double>(estimates.size());
  }
  PlanarEstimate out;
  out.covariance = info.inverse();
  const Eigen::Vector3d mean = out.covariance * weighted;
  out.position = {mean.x(), mean.y(), z};
  out.yaw = WrapAngle(mean.z());
  return out;
}

}  // namespace plantshadow
