#include "plantshadow/survey/joint_solver.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <sstream>

#include <Eigen/Geometry>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/adjusted_resection.h"
#include "plantshadow/geometry/bearing_residual.h"
#include "plantshadow/model/truth_shadow.h"
#include "plantshadow/model/view_geometry.h"
#include "plantshadow/plant/cameras.h"
#include "plantshadow/survey/adjusted_solver.h"

namespace plantshadow {
namespace {

// One camera's averaged bearing to one tag, and the sightings behind it.
struct TagBearing {
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitZ();
  double sigma = 0.0;
  std::vector<const TagObservation*> sightings;
};

struct JointCamera {
  std::string id;
  const Observations* unit = nullptr;
  std::map<int, TagBearing> tags;  // fine sightings by tag id
  bool started = false;
  Eigen::Matrix3d rotation0 = Eigen::Matrix3d::Identity();  // plant_from_camera, R = Exp(delta) R0
  double delta[3] = {0.0, 0.0, 0.0};
  double centre[3] = {0.0, 0.0, 0.0};
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Rigid3d Pose() const {
    return Rigid3d(Eigen::Matrix3d(Eigen::AngleAxisd(Eigen::Vector3d(delta[0], delta[1], delta[2]).norm(),
                                                     Eigen::Vector3d(delta[0], delta[1], delta[2]).normalized()) *
                                   rotation0),
                   Eigen::Vector3d(centre[0], centre[1], centre[2]));
  }
};

struct JointPoint {  // a landmark (with a survey prior) or a tie mark (none)
  int tag_id = -1;
  const Landmark* landmark = nullptr;
  const Facility* facility = nullptr;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  std::vector<size_t> cameras;  // indices into the camera list
  bool rejected = false;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

struct JointState {
  std::vector<JointCamera> cameras;
  std::vector<JointPoint> points;  // landmarks first, then tie marks
};

// The normalised bearing residual W E^T b(Exp(delta) R0, c, X) (adjusted_resection.h).
struct JointBearingCost {
  const Eigen::Matrix3d* rotation0;
  BearingTangent tangent;
  template <typename T>
  bool operator()(const T* delta, const T* centre, const T* x, T* r) const {
    NormalisedBearingResidual(*rotation0, tangent, delta, centre, x, r);
    return true;
  }
};

struct JointPriorCost {
  Eigen::Vector3d survey;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int a = 0; a < 3; ++a) r[a] = (x[a] - survey(a)) * inv_sigma;
    return true;
  }
};

double BearingSigma(const Observations& o, const TagObservation& t) {
  const double pixel = o.pixel_sigma / t.intrinsics.fx;
  return std::sqrt(o.angular_sigma * o.angular_sigma + pixel * pixel);
}

Result<std::map<int, TagBearing>> UnitBearings(const Observations& unit) {
  std::map<int, TagBearing> out;
  for (const TagObservation& t : unit.tags) {
    if (t.phase != ScanPhase::kFine) continue;
    PS_RETURN_IF_ERROR(t.intrinsics.Check());
    out[t.tag_id].sightings.push_back(&t);
  }
  for (auto& [tag, b] : out) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double s2 = 0.0;
    for (const TagObservation* t : b.sightings) {
      sum += TrueBearingOfPixel(unit.axis_correction, t->reported, t->intrinsics, t->centre);
      s2 += BearingSigma(unit, *t) * BearingSigma(unit, *t);
    }
    const double n = static_cast<double>(b.sightings.size());
    b.bearing = sum.normalized();
    b.sigma = std::sqrt(s2 / n) / std::sqrt(n);
  }
  return out;
}

// The units, one per camera of the plant, in the plant's camera order.
Result<JointState> GatherCameras(const Plant& plant, const std::vector<Observations>& units) {
  if (!HasCameraList(plant))
    return MakeError(ErrorCode::kInvalidArgument, plant.source_path + ": a joint solve needs a plant with a cameras: list");
  std::map<std::string, const Observations*> by_id;
  for (const Observations& u : units) {
    if (!FindCamera(plant, u.camera_id))
      return MakeError(ErrorCode::kInvalidArgument, "observations of camera \"" + u.camera_id +
                                                        "\": the plant has no such camera (its cameras: " +
                                                        [&] { std::string k; for (auto& id : CameraIds(plant)) k += (k.empty() ? "" : ", ") + id; return k; }() + ")");
    if (!by_id.emplace(u.camera_id, &u).second)
      return MakeError(ErrorCode::kInvalidArgument, "observations of camera \"" + u.camera_id + "\" given twice");
    if (!(u.angular_sigma > 0.0))
      return MakeError(ErrorCode::kInvalidArgument, "observations of camera \"" + u.camera_id + "\": angular_sigma_deg must be > 0");
    PS_RETURN_IF_ERROR(u.axis_correction.Check());
  }
  JointState s;
  for (const std::string& id : CameraIds(plant)) {
    auto it = by_id.find(id);
    if (it == by_id.end()) continue;  // not captured: reported by the caller's messages
    JointCamera c;
    c.id = id;
    c.unit = it->second;
    auto tags = UnitBearings(*c.unit);
    if (!tags.ok()) return tags.error().WithContext("camera " + id);
    c.tags = std::move(*tags);
    s.cameras.push_back(std::move(c));
  }
  if (s.cameras.empty()) return MakeError(ErrorCode::kInvalidArgument, "a joint solve needs the observations of at least one camera");
  return s;
}

// Landmarks (every seen one) then tie marks (facility marks seen by >= 2 cameras).
void CollectPoints(const Plant& plant, JointState& s) {
  auto seen_by = [&](int tag) {
    std::vector<size_t> ks;
    for (size_t k = 0; k < s.cameras.size(); ++k)
      if (s.cameras[k].tags.count(tag)) ks.push_back(k);
    return ks;
  };
  for (const Landmark& l : plant.landmarks) {
    JointPoint p;
    p.tag_id = l.tag_id;
    p.landmark = &l;
    p.x = l.position;
    p.cameras = seen_by(l.tag_id);
    if (!p.cameras.empty()) s.points.push_back(p);
  }
  for (const Facility& f : plant.facilities) {
    JointPoint p;
    p.tag_id = f.tag_id;
    p.facility = &f;
    p.cameras = seen_by(f.tag_id);
    if (p.cameras.size() >= 2) s.points.push_back(p);
  }
}

struct CameraCounts {
  int landmarks = 0;
  int ties = 0;
};
CameraCounts CountFor(const JointState& s, size_t k, bool started_ties_only) {
  CameraCounts n;
  for (const JointPoint& p : s.points) {
    if (p.rejected || std::find(p.cameras.begin(), p.cameras.end(), k) == p.cameras.end()) continue;
    if (p.landmark) {
      ++n.landmarks;
      continue;
    }
    if (!started_ties_only) {
      ++n.ties;
      continue;
    }
    for (size_t other : p.cameras)
      if (other != k && s.cameras[other].started) {
        ++n.ties;
        break;
      }
  }
  return n;
}

bool Solvable(const CameraCounts& n, const JointSolveOptions& o) {
  return n.landmarks >= 3 || (n.landmarks + n.ties >= 3 && n.ties >= o.min_tie_marks);
}

// A tie mark's start: the mean of its started cameras' rays cut at the mark's nominal height.
bool StartTiePoint(JointState& s, JointPoint& p) {
  const double h = p.facility->facility_from_marker.position.z();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t k : p.cameras) {
    const JointCamera& c = s.cameras[k];
    if (!c.started) continue;
    const Rigid3d pose = c.Pose();
    const Eigen::Vector3d w = pose.rotation * c.tags.at(p.tag_id).bearing;
    if (w.z() > -1e-6) continue;
    sum += pose.translation + (h - pose.translation.z()) / w.z() * w;
    ++n;
  }
  if (n == 0) return false;
  p.x = sum / n;
  return true;
}

LandmarkObservation StartObservation(const JointCamera& c, const JointPoint& p, double sigma) {
  const TagBearing& b = c.tags.at(p.tag_id);
  LandmarkObservation lo;
  lo.id = p.landmark ? p.landmark->id : "tie mark " + p.facility->id;
  lo.tag_id = p.tag_id;
  lo.position_in_plant = p.x;
  lo.survey_sigma = Eigen::Vector3d::Constant(sigma);
  lo.bearing_in_camera = b.bearing;
  lo.sigma_pan = lo.sigma_tilt = b.sigma;
  return lo;
}

// Start every camera: by its landmarks, then through tie marks of started cameras.
Status StartCameras(JointState& s, const JointSolveOptions& o) {
  for (bool progress = true; progress;) {
    progress = false;
    for (size_t k = 0; k < s.cameras.size(); ++k) {
      JointCamera& c = s.cameras[k];
      if (c.started) continue;
      const CameraCounts n = CountFor(s, k, true);
      const bool own = n.landmarks >= 3;
      if (!own && !Solvable(n, o)) continue;
      std::vector<LandmarkObservation> obs;
      for (JointPoint& p : s.points) {
        if (std::find(p.cameras.begin(), p.cameras.end(), k) == p.cameras.end()) continue;
        if (p.landmark) obs.push_back(StartObservation(c, p, p.landmark->survey_sigma));
        else if (!own && StartTiePoint(s, p)) obs.push_back(StartObservation(c, p, 0.05));
      }
      auto solved = SolveCameraAdjusted(obs, o.single.resection);
      if (!solved.ok()) continue;
      c.rotation0 = solved->camera.plant_from_camera.RotationMatrix();
      const Eigen::Vector3d t = solved->camera.plant_from_camera.translation;
      for (int a = 0; a < 3; ++a) c.centre[a] = t(a);
      c.started = true;
      progress = true;
    }
  }
  for (size_t k = 0; k < s.cameras.size(); ++k) {
    if (s.cameras[k].started) continue;
    const CameraCounts n = CountFor(s, k, false);
    return MakeError(ErrorCode::kDegenerate,
                     "camera " + s.cameras[k].id + " cannot be solved: it sees " + std::to_string(n.landmarks) +
                         " landmark(s) and " + std::to_string(n.ties) +
                         " tie mark(s) (marks another camera sees too); it needs 3 landmarks, or " +
                         std::to_string(o.min_tie_marks) + " tie marks with cameras that are solved");
  }
  for (JointPoint& p : s.points)
    if (p.facility) StartTiePoint(s, p);
  return Status::Ok();
}

struct AdjustOutcome {
  double cost = 0.0;
  int iterations = 0;
};

// One adjustment of the non-rejected points, then the covariance at the solution.
Result<AdjustOutcome> Adjust(JointState& s, const JointSolveOptions& o) {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (JointPoint& p : s.points) {
    if (p.rejected) continue;
    for (size_t k : p.cameras) {
      JointCamera& c = s.cameras[k];
      const TagBearing& b = c.tags.at(p.tag_id);
      auto* cost = new ceres::AutoDiffCostFunction<JointBearingCost, 2, 3, 3, 3>(
          new JointBearingCost{&c.rotation0, TangentOfBearing(b.bearing, b.sigma, b.sigma)});
      problem.AddResidualBlock(cost, new ceres::HuberLoss(o.huber_threshold), c.delta, c.centre, p.x.data());
    }
    if (p.landmark) {
      auto* prior = new ceres::AutoDiffCostFunction<JointPriorCost, 3, 3>(
          new JointPriorCost{p.landmark->position, 1.0 / p.landmark->survey_sigma});
      problem.AddResidualBlock(prior, nullptr, p.x.data());
    }
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) return MakeError(ErrorCode::kDegenerate, "joint adjustment: " + summary.message);
  // Re-centre every rotation so the covariance is the left perturbation's about the solution.
  for (JointCamera& c : s.cameras) {
    const Eigen::Vector3d d(c.delta[0], c.delta[1], c.delta[2]);
    if (d.norm() > 0) c.rotation0 = Eigen::AngleAxisd(d.norm(), d.normalized()).toRotationMatrix() * c.rotation0;
    c.delta[0] = c.delta[1] = c.delta[2] = 0.0;
  }
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (JointCamera& c : s.cameras) {
    blocks.emplace_back(c.delta, c.delta);
    blocks.emplace_back(c.delta, c.centre);
    blocks.emplace_back(c.centre, c.centre);
  }
  for (JointPoint& p : s.points)
    if (!p.rejected) blocks.emplace_back(p.x.data(), p.x.data());
  if (!covariance.Compute(blocks, &problem))
    return MakeError(ErrorCode::kDegenerate, "joint adjustment: the covariance is rank deficient (a camera or mark is not determined)");
  for (JointCamera& c : s.cameras) {
    double buf[36];
    covariance.GetCovarianceMatrixInTangentSpace({c.delta, c.centre}, buf);
    c.covariance = Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(buf);
  }
  for (JointPoint& p : s.points) {
    if (p.rejected) continue;
    double buf[9];
    covariance.GetCovarianceBlock(p.x.data(), p.x.data(), buf);
    p.covariance = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(buf);
  }
  return AdjustOutcome{summary.final_cost, static_cast<int>(summary.iterations.size())};
}

Eigen::Vector2d BearingResidual(const JointCamera& c, const TagBearing& b, const Eigen::Vector3d& x) {
  const JointBearingCost cost{&c.rotation0, TangentOfBearing(b.bearing, b.sigma, b.sigma)};
  double r[2];
  cost(c.delta, c.centre, x.data(), r);
  return Eigen::Vector2d(r[0], r[1]);
}

// T_i and its degrees of freedom for one landmark at the current solution.
void LandmarkTest(const JointState& s, const JointPoint& p, JointLandmarkReport* r) {
  double t = ((p.x - p.landmark->position) / p.landmark->survey_sigma).squaredNorm();
  for (size_t k : p.cameras) t += BearingResidual(s.cameras[k], s.cameras[k].tags.at(p.tag_id), p.x).squaredNorm();
  r->chi2 = t;
  r->dof = 2 * static_cast<int>(p.cameras.size());
  r->p_value = ChiSquareSurvivalEvenDof(t, r->dof);
  r->shift = (p.x - p.landmark->position).norm();
}

// Rejects the landmark with the smallest p-value below alpha if the network stays solvable.
bool RejectWorstLandmark(JointState& s, const JointSolveOptions& o, std::vector<JointLandmarkReport>& reports) {
  int active = 0;
  for (const JointPoint& p : s.points) active += p.landmark && !p.rejected ? 1 : 0;
  if (active <= 4) return false;
  std::vector<std::pair<double, size_t>> candidates;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const JointPoint& p = s.points[i];
    if (!p.landmark || p.rejected) continue;
    JointLandmarkReport r;
    LandmarkTest(s, p, &r);
    if (r.p_value < o.rejection_alpha) candidates.emplace_back(r.p_value, i);
  }
  std::sort(candidates.begin(), candidates.end());
  for (const auto& [pv, i] : candidates) {
    JointPoint& p = s.points[i];
    p.rejected = true;
    bool ok = true;
    for (size_t k = 0; k < s.cameras.size(); ++k) ok = ok && Solvable(CountFor(s, k, false), o);
    if (!ok) {
      p.rejected = false;
      continue;
    }
    JointLandmarkReport r;
    LandmarkTest(s, p, &r);
    r.id = p.landmark->id;
    r.tag_id = p.tag_id;
    r.rejected = true;
    std::ostringstream m;
    m.precision(3);
    m << "landmark " << r.id << " (tag " << r.tag_id << ") rejected: seen by " << p.cameras.size()
      << " camera(s), chi-square " << r.chi2 << " with " << r.dof << " dof (p = " << r.p_value
      << "), " << r.shift * 1e3 << " mm from its survey in the adjustment; it may have been bumped or misread";
    r.message = m.str();
    reports.push_back(r);
    return true;
  }
  return false;
}

}  // namespace

double ChiSquareSurvivalEvenDof(double x, int dof) {
  PS_CHECK(dof >= 2 && dof % 2 == 0, "even dof >= 2");
  if (!(x > 0.0)) return 1.0;
  const double h = 0.5 * x;
  double term = 1.0;
  double sum = 1.0;
  for (int j = 1; j < dof / 2; ++j) {
    term *= h / j;
    sum += term;
  }
  return std::min(1.0, std::exp(-h) * sum);
}

Status JointSolveOptions::Check() const {
  PS_RETURN_IF_ERROR(single.Check());
  if (!(huber_threshold > 0.0) || !(rejection_alpha > 0.0 && rejection_alpha < 1.0) || min_tie_marks < 3 ||
      max_iterations < 1)
    return MakeError(ErrorCode::kInvalidArgument,
                     "joint solve: huber_threshold > 0, 0 < rejection_alpha < 1, min_tie_marks >= 3, max_iterations >= 1");
  return Status::Ok();
}

namespace {

// The facility of a tie mark: (x, y) from its intersected point, yaw from its cameras.
Result<FacilityResult> TieFacility(const JointPoint& p, const std::vector<FacilityEstimate>& per_camera,
                                   const MarkerMounting& mounting) {
  double info = 0.0;
  double weighted = 0.0;
  const double yaw0 = per_camera.front().marker.yaw;
  for (const FacilityEstimate& e : per_camera) {
    const double w = 1.0 / std::max(e.marker.covariance(2, 2), 1e-18);
    info += w;
    weighted += w * (yaw0 + WrapAngle(e.marker.yaw - yaw0));
  }
  const double gamma_m = WrapAngle(weighted / info);
  Eigen::Matrix<double, 6, 6> in = Eigen::Matrix<double, 6, 6>::Zero();
  in.block<2, 2>(0, 0) = p.covariance.block<2, 2>(0, 0);
  in(2, 2) = 1.0 / info;
  in(3, 3) = in(4, 4) = mounting.sigma_position * mounting.sigma_position;
  in(5, 5) = mounting.sigma_yaw * mounting.sigma_yaw;
  // gamma_f = gamma_m - gamma_fm, p_f = p_m - Rz(gamma_f) t_fm (facility_uncertainty.h).
  const PlanarPose& fm = mounting.facility_from_marker;
  const double gamma_f = WrapAngle(gamma_m - fm.yaw);
  const double cf = std::cos(gamma_f), sf = std::sin(gamma_f);
  const Eigen::Vector2d t(fm.position.x(), fm.position.y());
  const Eigen::Vector2d d_gamma(sf * t.x() + cf * t.y(), -cf * t.x() + sf * t.y());
  Eigen::Matrix<double, 3, 6> j = Eigen::Matrix<double, 3, 6>::Zero();
  j.block<2, 2>(0, 0).setIdentity();
  j.block<2, 1>(0, 2) = d_gamma;
  j.block<2, 2>(0, 3) << -cf, sf, -sf, -cf;
  j.block<2, 1>(0, 5) = -d_gamma;
  j(2, 2) = 1.0;
  j(2, 5) = -1.0;
  FacilityResult fr = FacilityEntry(*p.facility);
  fr.found = true;
  fr.plant_from_marker = {p.x, gamma_m};
  const Eigen::Vector2d pf = p.x.head<2>() - Eigen::Vector2d(cf * t.x() - sf * t.y(), sf * t.x() + cf * t.y());
  fr.plant_from_facility = {Eigen::Vector3d(pf.x(), pf.y(), p.x.z() - fm.position.z()), gamma_f};
  fr.covariance = j * in * j.transpose();
  return fr;
}

}  // namespace

namespace {

// Every facility: from its tie point, or from the one camera that saw it.
Status LocateFacilities(const Plant& plant, const JointState& s, JointSolution& out) {
  const double quad_edge = plant.markers.QuadEdge();
  for (const Facility& f : plant.facilities) {
    JointFacilityReport report;
    report.id = f.id;
    MarkerMounting mounting;
    mounting.facility_from_marker = f.facility_from_marker;
    mounting.sigma_position = f.mounting_sigma_position;  // per facility (plant file)
    mounting.sigma_yaw = f.mounting_sigma_yaw;
    std::vector<FacilityEstimate> per_camera;
    int sightings = 0;
    for (const JointCamera& c : s.cameras) {
      auto it = c.tags.find(f.tag_id);
      if (it == c.tags.end()) continue;
      report.cameras.push_back(c.id);
      const CameraPoseWithCovariance pose{c.Pose(), c.covariance};
      std::vector<PlanarEstimate> markers, facilities;
      for (const TagObservation* t : it->second.sightings) {
        auto e = LocateFacilityAdjusted(pose, MarkSightingOf(*c.unit, *t, quad_edge), mounting, f.id);
        if (!e.ok()) return e.error().WithContext("facility " + f.id + " seen by camera " + c.id);
        markers.push_back(e->marker);
        facilities.push_back(e->facility);
        ++sightings;
      }
      per_camera.push_back({CombinePlanarEstimates(markers), CombinePlanarEstimates(facilities)});
    }
    FacilityResult fr = FacilityEntry(f);
    if (per_camera.empty()) {
      out.messages.push_back("facility " + f.id + " (" + f.name + "): its tag " + std::to_string(f.tag_id) +
                             " was seen by no camera; no pose");
    } else {
      const auto tie = std::find_if(s.points.begin(), s.points.end(),
                                    [&](const JointPoint& p) { return p.facility == &f; });
      if (tie != s.points.end()) {
        auto located = TieFacility(*tie, per_camera, mounting);
        if (!located.ok()) return located.error();
        fr = *located;
        report.tie_mark = true;
        report.marker_z = tie->x.z();
      } else {
        fr.found = true;
        fr.plant_from_marker = {per_camera[0].marker.position, per_camera[0].marker.yaw};
        fr.plant_from_facility = {per_camera[0].facility.position, per_camera[0].facility.yaw};
        fr.covariance = per_camera[0].facility.covariance;
      }
      fr.observations = sightings;
      fr.cameras = report.cameras;
    }
    out.shadow.facilities.push_back(fr);
    out.facilities.push_back(report);
  }
  return Status::Ok();
}

void ReportCameras(const Plant& plant, const JointState& s, JointSolution& out) {
  for (size_t k = 0; k < s.cameras.size(); ++k) {
    const JointCamera& c = s.cameras[k];
    JointCameraReport r;
    r.id = c.id;
    r.camera = c.unit->camera;
    r.pose = {c.Pose(), c.covariance};
    r.camera_seconds = c.unit->TotalSeconds();
    double sum2 = 0.0;
    for (const JointPoint& p : s.points) {
      if (p.rejected || std::find(p.cameras.begin(), p.cameras.end(), k) == p.cameras.end()) continue;
      if (p.landmark) r.landmarks.push_back(p.landmark->id);
      else ++r.tie_marks;
      const Eigen::Vector2d res = BearingResidual(c, c.tags.at(p.tag_id), p.x);
      sum2 += res.squaredNorm() / 2.0;
      r.max_normalised = std::max(r.max_normalised, res.cwiseAbs().maxCoeff());
      ++r.bearings;
    }
    r.rms_normalised = r.bearings > 0 ? std::sqrt(sum2 / r.bearings) : 0.0;
    r.through_tie_marks = r.landmarks.size() < 3;
    for (const auto& entry : c.tags) {
      const int tag = entry.first;
      const bool tie = std::any_of(s.points.begin(), s.points.end(), [&](const JointPoint& p) { return p.tag_id == tag; });
      if (!tie && plant.FindFacilityByTag(tag)) ++r.single_marks;
    }
    out.shadow.cameras.push_back({c.id, c.unit->camera, r.pose.plant_from_camera, c.covariance});
    if (r.through_tie_marks)
      out.messages.push_back("camera " + c.id + " was solved through " + std::to_string(r.tie_marks) + " tie marks and " +
                             std::to_string(r.landmarks.size()) + " landmark(s)");
    out.cameras.push_back(r);
  }
}

// Every landmark of the plant: its test, the cameras that saw it, its result in the shadow.
void ReportLandmarks(const Plant& plant, const JointState& s, JointSolution& out) {
  std::vector<JointLandmarkReport> rejected = std::move(out.landmarks);
  out.landmarks.clear();
  for (const Landmark& l : plant.landmarks) {
    JointLandmarkReport r;
    r.id = l.id;
    r.tag_id = l.tag_id;
    LandmarkResult lr;
    lr.id = l.id;
    lr.tag_id = l.tag_id;
    const auto p = std::find_if(s.points.begin(), s.points.end(), [&](const JointPoint& q) { return q.landmark == &l; });
    if (p == s.points.end()) {
      r.message = lr.message = "not seen";
      out.messages.push_back("landmark " + l.id + " (tag " + std::to_string(l.tag_id) + ") was seen by no camera");
    } else {
      for (size_t k : p->cameras) r.cameras.push_back(s.cameras[k].id);
      const auto rej = std::find_if(rejected.begin(), rejected.end(), [&](const JointLandmarkReport& q) { return q.id == l.id; });
      if (rej != rejected.end()) {
        r = *rej;
        for (size_t k : p->cameras) r.cameras.push_back(s.cameras[k].id);
        out.messages.push_back(r.message);
      } else {
        LandmarkTest(s, *p, &r);
      }
      lr.found = true;
      lr.rejected = r.rejected;
      lr.message = r.message;
      lr.normalized_residual = std::sqrt(r.chi2 / std::max(1, r.dof));
      for (size_t k : p->cameras) {  // the largest angle to the surveyed position over its cameras
        const JointCamera& c = s.cameras[k];
        const Rigid3d pose = c.Pose();
        const Eigen::Vector3d to_survey = (pose.rotation.inverse() * (l.position - pose.translation)).normalized();
        lr.residual = std::max(lr.residual, std::acos(std::clamp(to_survey.dot(c.tags.at(l.tag_id).bearing), -1.0, 1.0)));
      }
    }
    out.landmarks.push_back(r);
    out.shadow.landmarks.push_back(lr);
  }
}

}  // namespace

Result<JointSolution> SolveJointShadow(const Plant& plant, const std::vector<Observations>& units,
                                       const JointSolveOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  auto state = GatherCameras(plant, units);
  if (!state.ok()) return state.error();
  JointState& s = *state;
  CollectPoints(plant, s);
  PS_RETURN_IF_ERROR(StartCameras(s, options));
  JointSolution out;
  double cost = 0.0;
  int iterations = 0;
  for (;;) {
    auto adjusted = Adjust(s, options);
    if (!adjusted.ok()) return adjusted.error();
    ++out.solves;
    cost = adjusted->cost;
    iterations += adjusted->iterations;
    if (!options.reject_outliers || !RejectWorstLandmark(s, options, out.landmarks)) break;
  }
  Shadow& shadow = out.shadow;
  shadow.plant_name = plant.name;
  shadow.hall_name = plant.hall_name;
  shadow.method = "joint";
  shadow.strategy = s.cameras.front().unit->strategy;
  for (const JointCamera& c : s.cameras) {
    shadow.camera += (shadow.camera.empty() ? "" : "; ") + c.id + ": " + c.unit->camera;
    shadow.camera_seconds = std::max(shadow.camera_seconds, c.unit->TotalSeconds());  // cameras scan side by side
  }
  shadow.plant_from_camera = s.cameras.front().Pose();
  shadow.camera_covariance = s.cameras.front().covariance;
  for (const std::string& id : CameraIds(plant))
    if (std::none_of(s.cameras.begin(), s.cameras.end(), [&](const JointCamera& c) { return c.id == id; }))
      out.messages.push_back("camera " + id + " has no observations; its marks are measured only where other cameras see them");
  ReportCameras(plant, s, out);
  ReportLandmarks(plant, s, out);
  PS_RETURN_IF_ERROR(LocateFacilities(plant, s, out));
  int ties = 0;
  for (const JointPoint& p : s.points) ties += p.facility ? 1 : 0;
  std::ostringstream r;
  r << "joint adjustment of " << s.cameras.size() << " cameras: " << ties << " tie marks, " << out.solves
    << " solve(s), " << iterations << " iterations, final cost " << cost;
  out.report = r.str();
  return out;
}

}  // namespace plantshadow
