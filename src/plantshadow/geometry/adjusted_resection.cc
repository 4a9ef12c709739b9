#include "plantshadow/geometry/adjusted_resection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/bearing_residual.h"
#include "plantshadow/geometry/p3p.h"
#include "plantshadow/geometry/umeyama.h"

namespace plantshadow {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

std::string Name(const std::string& id, int tag_id) {
  std::string s = "landmark " + id;
  if (tag_id >= 0) s += " (tag " + std::to_string(tag_id) + ")";
  return s;
}
std::string Name(const LandmarkObservation& l) { return Name(l.id, l.tag_id); }

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

// Everything the solvers need per landmark, prepared once.
struct Prepared {
  Eigen::Vector3d bearing;  // the measured unit bearing u
  BearingTangent tangent;
  Eigen::Vector3d survey;
  Eigen::Vector3d inv_sigma;  // 1 / survey sigma per axis
};

struct State {
  Eigen::Matrix3d rotation;  // plant_from_camera
  Eigen::Vector3d centre;    // camera centre in plant
  std::vector<Eigen::Vector3d> landmarks;
};

// Block cost T_i = |r_angular|^2 + |r_prior|^2.
double BlockCost(const State& s, const Prepared& p, size_t i) {
  const Eigen::Vector3d d = s.landmarks[i] - s.centre;
  const Eigen::Vector3d b = s.rotation.transpose() * d / d.norm();
  const Eigen::Vector2d ra = (p.tangent.basis.transpose() * b).cwiseQuotient(p.tangent.sigma);
  const Eigen::Vector3d rp = (s.landmarks[i] - p.survey).cwiseProduct(p.inv_sigma);
  return ra.squaredNorm() + rp.squaredNorm();
}

double AngleToSurvey(const State& s, const Prepared& p, const Eigen::Vector3d& u) {
  const Eigen::Vector3d b = s.rotation.transpose() * (p.survey - s.centre);
  return std::atan2(b.cross(u).norm(), b.dot(u));
}

double Huber(double t, double k) { return t <= k * k ? t : 2.0 * k * std::sqrt(t) - k * k; }
double HuberWeight(double t, double k) { return t <= k * k ? 1.0 : k / std::sqrt(t); }

// The bearing to the surveyed landmark tested against the measurement with the
// survey sigma propagated into the angular residual (2 dof chi-square).
double SurveyReferencedStatistic(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& centre, const Prepared& p,
                                 bool* in_front) {
  const BearingResidualJacobian e = EvaluateBearingResidual(rotation, centre, p.survey, p.tangent);
  const Eigen::Vector3d b = rotation.transpose() * (p.survey - centre).normalized();
  // In front: the predicted bearing on the measured one's side. (e_pan x e_tilt
  // is -u away from the pan axis, +u near it, so it cannot stand in for u.)
  if (in_front != nullptr) *in_front = b.dot(p.bearing) > 0.0;
  const Eigen::Matrix3d survey_cov = p.inv_sigma.cwiseInverse().cwiseAbs2().asDiagonal();
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() + e.d_landmark * survey_cov * e.d_landmark.transpose();
  return e.residual.dot(cov.ldlt().solve(e.residual));
}

double TotalCost(const State& s, const std::vector<Prepared>& prep, const std::vector<size_t>& active, double k) {
  double cost = 0.0;
  for (size_t i : active) cost += 0.5 * Huber(BlockCost(s, prep[i], i), k);
  return cost;
}

struct SolveOutcome {
  int iterations = 0;
  double cost = 0.0;
  Matrix6d covariance = Matrix6d::Zero();
  bool ok = true;
};

// Gauss-Newton (IRLS for Huber) with the landmarks eliminated by the Schur complement.
SolveOutcome SolveGaussNewton(State& s, const std::vector<Prepared>& prep, const std::vector<size_t>& active,
                              const AdjustedResectionOptions& opt) {
  SolveOutcome out;
  const size_t n = prep.size();
  std::vector<Eigen::Matrix<double, 6, 3>> h_px(n);
  std::vector<Eigen::Matrix3d> h_xx_inv(n);
  std::vector<Eigen::Vector3d> g_x(n);
  const double k = opt.huber_threshold;
  auto build = [&](Matrix6d& schur, Vector6d& grad) {
    schur.setZero();
    grad.setZero();
    for (size_t i : active) {
      const Prepared& p = prep[i];
      const BearingResidualJacobian e = EvaluateBearingResidual(s.rotation, s.centre, s.landmarks[i], p.tangent);
      const Eigen::Vector3d rp = (s.landmarks[i] - p.survey).cwiseProduct(p.inv_sigma);
      const double w = HuberWeight(e.residual.squaredNorm() + rp.squaredNorm(), k);
      const Matrix6d h_pp = w * e.d_pose.transpose() * e.d_pose;
      h_px[i] = w * e.d_pose.transpose() * e.d_landmark;
      Eigen::Matrix3d h_xx = e.d_landmark.transpose() * e.d_landmark;
      h_xx.diagonal() += p.inv_sigma.cwiseAbs2();
      h_xx *= w;
      h_xx_inv[i] = h_xx.inverse();
      g_x[i] = w * (e.d_landmark.transpose() * e.residual + p.inv_sigma.cwiseProduct(rp));
      schur += h_pp - h_px[i] * h_xx_inv[i] * h_px[i].transpose();
      grad += w * e.d_pose.transpose() * e.residual - h_px[i] * h_xx_inv[i] * g_x[i];
    }
  };
  Matrix6d schur;
  Vector6d grad;
  double cost = TotalCost(s, prep, active, k);
  for (int it = 0; it < opt.max_iterations; ++it) {
    build(schur, grad);
    const Eigen::LDLT<Matrix6d> ldlt(schur);
    if (ldlt.info() != Eigen::Success) {
      out.ok = false;
      break;
    }
    const Vector6d dp = -ldlt.solve(grad);
    std::vector<Eigen::Vector3d> dx(n, Eigen::Vector3d::Zero());
    for (size_t i : active) dx[i] = -h_xx_inv[i] * (g_x[i] + h_px[i].transpose() * dp);
    double step = 1.0;
    State trial = s;
    double trial_cost = cost;
    for (int halving = 0; halving < 20; ++halving) {
      trial.rotation = ExpSO3(step * dp.head<3>()) * s.rotation;
      trial.centre = s.centre + step * dp.tail<3>();
      for (size_t i : active) trial.landmarks[i] = s.landmarks[i] + step * dx[i];
      trial_cost = TotalCost(trial, prep, active, k);
      if (trial_cost <= cost * (1.0 + 1e-12) + 1e-300) break;
      step *= 0.5;
    }
    ++out.iterations;
    double max_dx = 0.0;
    for (size_t i : active) max_dx = std::max(max_dx, dx[i].cwiseAbs().maxCoeff());
    const double step_size = step * std::max(dp.cwiseAbs().maxCoeff(), max_dx);
    if (trial_cost <= cost * (1.0 + 1e-12) + 1e-300) {
      s = trial;
      cost = trial_cost;
    }
    if (step_size < opt.step_tolerance) break;
  }
  build(schur, grad);
  out.cost = cost;
  out.covariance = schur.ldlt().solve(Matrix6d::Identity());
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  return out;
}

// The same problem in Ceres, rotation as a left perturbation omega of `rotation0`.
struct CeresBlockCost {
  const Eigen::Matrix3d* rotation0;
  const Prepared* prep;
  template <typename T>
  bool operator()(const T* omega, const T* centre, const T* x, T* r) const {
    NormalisedBearingResidual(*rotation0, prep->tangent, omega, centre, x, r);
    for (int a = 0; a < 3; ++a) r[2 + a] = (x[a] - prep->survey(a)) * prep->inv_sigma(a);
    return true;
  }
};

SolveOutcome SolveCeres(State& s, const std::vector<Prepared>& prep, const std::vector<size_t>& active,
                        const AdjustedResectionOptions& opt) {
  SolveOutcome out;
  Eigen::Matrix3d rotation0 = s.rotation;
  double omega[3] = {0.0, 0.0, 0.0};
  double centre[3] = {s.centre.x(), s.centre.y(), s.centre.z()};
  std::vector<Eigen::Vector3d> x = s.landmarks;
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (size_t i : active) {
    auto* cost = new ceres::AutoDiffCostFunction<CeresBlockCost, 5, 3, 3, 3>(new CeresBlockCost{&rotation0, &prep[i]});
    problem.AddResidualBlock(cost, new ceres::HuberLoss(opt.huber_threshold), omega, centre, x[i].data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.max_num_iterations = opt.max_iterations;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.cost = summary.final_cost;
  out.ok = summary.IsSolutionUsable();
  // Re-centre the perturbation so that the covariance is the one of the stated
  // left perturbation about the solution.
  rotation0 = ExpSO3(Eigen::Vector3d(omega[0], omega[1], omega[2])) * rotation0;
  omega[0] = omega[1] = omega[2] = 0.0;
  s.rotation = rotation0;
  s.centre = Eigen::Vector3d(centre[0], centre[1], centre[2]);
  for (size_t i : active) s.landmarks[i] = x[i];
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  cov_options.num_threads = 1;
  ceres::Covariance covariance(cov_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {
      {omega, omega}, {omega, centre}, {centre, centre}};
  if (!covariance.Compute(blocks, &problem)) {
    out.ok = false;
    return out;
  }
  double buf[36];
  const double* params[2] = {omega, centre};
  covariance.GetCovarianceMatrixInTangentSpace(std::vector<const double*>(params, params + 2), buf);
  out.covariance = Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(buf);
  return out;
}

Status Validate(const std::vector<LandmarkObservation>& ls, const AdjustedResectionOptions& opt) {
  PS_RETURN_IF_ERROR(opt.Check());
  if (ls.size() < 3) {
    return MakeError(ErrorCode::kDegenerate, "resection: need at least 3 landmarks with bearings, got " +
                                                 std::to_string(ls.size()));
  }
  for (size_t i = 0; i < ls.size(); ++i) {
    const LandmarkObservation& l = ls[i];
    const std::string name = Name(l);
    if (!l.position_in_plant.allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument, "resection: " + name + ": surveyed position is not finite");
    }
    if (!l.bearing_in_camera.allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument, "resection: " + name + ": bearing is not finite");
    }
    if (std::abs(l.bearing_in_camera.norm() - 1.0) > 1e-6) {
      return MakeError(ErrorCode::kInvalidArgument, "resection: " + name + ": bearing must be a unit vector (|u| = " +
                                                        std::to_string(l.bearing_in_camera.norm()) + ")");
    }
    if (!(l.sigma_pan > 0.0) || !(l.sigma_tilt > 0.0) || !std::isfinite(l.sigma_pan) || !std::isfinite(l.sigma_tilt)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "resection: " + name + ": angular sigmas must be finite and > 0 radians (pan " +
                           std::to_string(l.sigma_pan) + ", tilt " + std::to_string(l.sigma_tilt) + ")");
    }
    if (!(l.survey_sigma.minCoeff() > 0.0) || !l.survey_sigma.allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "resection: " + name + ": survey sigma must be finite and > 0 metres on every axis");
    }
    for (size_t j = 0; j < i; ++j) {
      if (ls[j].id == l.id) {
        return MakeError(ErrorCode::kInvalidArgument, "resection: landmark id '" + l.id + "' appears twice");
      }
      if ((ls[j].position_in_plant - l.position_in_plant).norm() < 1e-6) {
        return MakeError(ErrorCode::kDegenerate,
                         "resection: " + Name(ls[j]) + " and " + name + " are at the same surveyed position");
      }
      const double angle = std::atan2(ls[j].bearing_in_camera.cross(l.bearing_in_camera).norm(),
                                      ls[j].bearing_in_camera.dot(l.bearing_in_camera));
      if (angle < opt.min_bearing_separation) {
        return MakeError(ErrorCode::kDegenerate, "resection: " + Name(ls[j]) + " and " + name +
                                                     " were seen along the same bearing (they cannot both be right)");
      }
    }
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& l : ls) mean += l.position_in_plant;
  mean /= static_cast<double>(ls.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& l : ls) scatter += (l.position_in_plant - mean) * (l.position_in_plant - mean).transpose();
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  // Second-largest spread below 1 mm RMS (relative to the largest): collinear.
  if (!(eig(1) > std::max(1e-6 * static_cast<double>(ls.size()), 1e-10 * eig(2)))) {
    std::string names;
    for (const auto& l : ls) names += (names.empty() ? "" : ", ") + l.id;
    return MakeError(ErrorCode::kDegenerate, "resection: landmarks " + names +
                                                 " are collinear; they do not fix the rotation about their line");
  }
  return Status::Ok();
}

// Grunert's P3P on landmark triplets for the RANSAC start (robust_estimation.h).
struct StartPose {
  Rigid3d pose;
  Eigen::Matrix3d rotation;  // pose.RotationMatrix(), once per candidate
};

class P3PStartEstimator {
 public:
  using Model = StartPose;
  static constexpr size_t kMinimalSampleSize = 3;

  P3PStartEstimator(const std::vector<LandmarkObservation>& ls, const std::vector<Prepared>& prep,
                    const Eigen::Vector3d& pan_axis_hint)
      : ls_(ls), prep_(prep), hint_(pan_axis_hint), hint_norm_(pan_axis_hint.norm()) {}

  size_t NumData() const { return ls_.size(); }

  // Nothing from a collinear triplet; else up to four poses.
  void MinimalSolver(const std::vector<size_t>& sample, std::vector<Model>* models) const {
    const Eigen::Vector3d& a = ls_[sample[0]].position_in_plant;
    const Eigen::Vector3d& b = ls_[sample[1]].position_in_plant;
    const Eigen::Vector3d& c = ls_[sample[2]].position_in_plant;
    if ((b - a).cross(c - a).norm() < 1e-9) return;
    const auto sols = SolveP3P({ls_[sample[0]].bearing_in_camera, ls_[sample[1]].bearing_in_camera,
                                ls_[sample[2]].bearing_in_camera},
                               {a, b, c});
    for (const Rigid3d& sol : sols) models->push_back({sol, sol.RotationMatrix()});
  }

  // The survey-referenced statistic; a landmark behind the camera cannot fit.
  double Residual2(const Model& m, size_t i) const {
    bool in_front = true;
    const double t = SurveyReferencedStatistic(m.rotation, m.pose.translation, prep_[i], &in_front);
    return in_front ? t : std::numeric_limits<double>::infinity();
  }

  // The pan-axis hint: 1e-3 (1 - cos(angle of C's +z to the hint)).
  double Penalty(const Model& m) const {
    return hint_norm_ > 0.0 ? 1e-3 * (1.0 - m.rotation.col(2).dot(hint_) / hint_norm_) : 0.0;
  }

 private:
  const std::vector<LandmarkObservation>& ls_;
  const std::vector<Prepared>& prep_;
  Eigen::Vector3d hint_;
  double hint_norm_;
};

std::vector<Prepared> Prepare(const std::vector<LandmarkObservation>& ls) {
  std::vector<Prepared> prep(ls.size());
  for (size_t i = 0; i < ls.size(); ++i) {
    prep[i].bearing = ls[i].bearing_in_camera;
    prep[i].tangent = TangentOfBearing(ls[i].bearing_in_camera, ls[i].sigma_pan, ls[i].sigma_tilt);
    prep[i].survey = ls[i].position_in_plant;
    prep[i].inv_sigma = ls[i].survey_sigma.cwiseInverse();
  }
  return prep;
}

// (a) The RANSAC start, then refined from its inliers: depths from the pose,
// then a rigid Umeyama alignment, three times.
Result<State> StartState(const std::vector<LandmarkObservation>& ls, const std::vector<Prepared>& prep,
                         const AdjustedResectionOptions& opt, AdjustedResection* result) {
  RansacOptions ransac;
  ransac.exhaustive_max_data = opt.exhaustive_max_landmarks;
  ransac.max_iterations = opt.ransac_iterations;
  ransac.seed = opt.ransac_seed;
  ransac.inlier_threshold = opt.start_inlier_sigma;
  const auto start = Ransac(P3PStartEstimator(ls, prep, opt.pan_axis_hint_in_plant), ransac);
  if (!start.ok() && start.error().code == ErrorCode::kDegenerate) {
    return MakeError(ErrorCode::kDegenerate,
                     "resection: no landmark triplet gives a camera pose (P3P found no solution with the landmarks in "
                     "front of the camera); check the landmark ids and their surveyed positions");
  }
  if (!start.ok()) return start.error().WithContext("resection");
  result->start = start->report;
  const double thr2 = opt.start_inlier_sigma * opt.start_inlier_sigma;
  State state{start->model.rotation, start->model.pose.translation, {}};
  for (int round = 0; round < 3; ++round) {
    std::vector<Eigen::Vector3d> in_camera, in_plant;
    for (size_t m = 0; m < ls.size(); ++m) {
      if (SurveyReferencedStatistic(state.rotation, state.centre, prep[m], nullptr) >= thr2) continue;
      in_camera.push_back((ls[m].position_in_plant - state.centre).norm() * ls[m].bearing_in_camera);
      in_plant.push_back(ls[m].position_in_plant);
    }
    result->inliers_at_start = static_cast<int>(in_camera.size());
    if (in_camera.size() < 3) break;
    const auto align = AlignUmeyama(in_camera, in_plant, UmeyamaScale::kFixedToOne);
    if (!align.ok()) break;
    state.rotation = align->dst_from_src.RotationMatrix();
    state.centre = align->dst_from_src.translation;
  }
  for (const auto& l : ls) state.landmarks.push_back(l.position_in_plant);
  return state;
}

// (c) The landmark with the largest block cost above rejection_chi2, or none.
std::optional<size_t> WorstLandmark(const State& s, const std::vector<Prepared>& prep,
                                    const std::vector<size_t>& active, const AdjustedResectionOptions& opt,
                                    double* cost) {
  std::optional<size_t> worst;
  *cost = opt.rejection_chi2;
  for (size_t i : active) {
    const double t = BlockCost(s, prep[i], i);
    if (t > *cost) {
      *cost = t;
      worst = i;
    }
  }
  return worst;
}

// (b) + (c): the adjustment, then rejection and re-solve while a landmark fails the test.
Result<SolveOutcome> AdjustAndReject(const std::vector<LandmarkObservation>& ls, const std::vector<Prepared>& prep,
                                     const AdjustedResectionOptions& opt, State* state, AdjustedResection* result) {
  std::vector<size_t> active(ls.size());
  for (size_t i = 0; i < ls.size(); ++i) active[i] = i;
  while (true) {
    const SolveOutcome outcome = opt.solver == AdjustedResectionOptions::Solver::kCeres
                                     ? SolveCeres(*state, prep, active, opt)
                                     : SolveGaussNewton(*state, prep, active, opt);
    result->iterations += outcome.iterations;
    ++result->solves;
    if (!outcome.ok || !outcome.covariance.allFinite()) {
      return MakeError(ErrorCode::kDegenerate,
                       "resection: the adjustment did not converge to a usable solution (the landmark geometry may "
                       "not determine the camera pose)");
    }
    if (!opt.reject_outliers || active.size() < 4) return outcome;
    double worst_t = 0.0;
    const std::optional<size_t> worst = WorstLandmark(*state, prep, active, opt, &worst_t);
    if (!worst) return outcome;
    LandmarkResidual& r = result->residuals[*worst];
    r.rejection = LandmarkRejection::kChiSquare;
    r.rejection_angle = AngleToSurvey(*state, prep[*worst], ls[*worst].bearing_in_camera);
    r.rejection_sigmas = std::sqrt(worst_t);
    result->rejection_messages.push_back(RejectionMessage(r));
    active.erase(std::find(active.begin(), active.end(), *worst));
    state->landmarks[*worst] = prep[*worst].survey;
  }
}

// Final residuals of the landmarks kept; rejected ones are re-evaluated at the final pose.
void FinalResiduals(const std::vector<LandmarkObservation>& ls, const std::vector<Prepared>& prep, const State& state,
                    AdjustedResection* result) {
  for (size_t i = 0; i < ls.size(); ++i) {
    LandmarkResidual& r = result->residuals[i];
    r.angle_to_survey = AngleToSurvey(state, prep[i], ls[i].bearing_in_camera);
    if (r.rejected()) {
      r.normalised = std::sqrt(SurveyReferencedStatistic(state.rotation, state.centre, prep[i], nullptr));
    } else {
      r.normalised = std::sqrt(BlockCost(state, prep[i], i));
      r.landmark_shift = state.landmarks[i] - prep[i].survey;
    }
  }
}

}  // namespace

BearingTangent TangentOfBearing(const Eigen::Vector3d& u, double sigma_pan, double sigma_tilt) {
  BearingTangent t;
  const double sin_theta = std::hypot(u.x(), u.y());
  if (sin_theta < 1e-9) {
    t.basis.col(0) = Eigen::Vector3d::UnitY();
    t.basis.col(1) = u.cross(Eigen::Vector3d::UnitY()).normalized();
    t.basis.col(0) = t.basis.col(1).cross(u).normalized();
  } else {
    const double cos_phi = u.x() / sin_theta;
    const double sin_phi = u.y() / sin_theta;
    const double cos_theta = u.z();
    t.basis.col(0) = Eigen::Vector3d(-sin_phi, cos_phi, 0.0);
    t.basis.col(1) = Eigen::Vector3d(cos_theta * cos_phi, cos_theta * sin_phi, -sin_theta);
  }
  t.sigma = Eigen::Vector2d(sigma_pan * std::max(sin_theta, 1e-3), sigma_tilt);
  return t;
}

BearingResidualJacobian EvaluateBearingResidual(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& centre,
                                                const Eigen::Vector3d& landmark, const BearingTangent& tangent) {
  BearingResidualJacobian out;
  const Eigen::Vector3d d = landmark - centre;
  const Eigen::Vector3d p = rotation.transpose() * d;
  const double norm = p.norm();
  const Eigen::Vector3d b = p / norm;
  Eigen::Matrix<double, 2, 3> w_et = tangent.basis.transpose();
  w_et.row(0) /= tangent.sigma(0);
  w_et.row(1) /= tangent.sigma(1);
  out.residual = w_et * b;
  // db/dp = (I - b b^T) / |p|; dp/d(theta) = R^T [d]x (left perturbation), dp/dc = -R^T, dp/dX = R^T.
  const Eigen::Matrix<double, 2, 3> d_p = w_et * (Eigen::Matrix3d::Identity() - b * b.transpose()) / norm;
  const Eigen::Matrix<double, 2, 3> d_world = d_p * rotation.transpose();
  out.d_pose.leftCols<3>() = d_world * Skew(d);
  out.d_pose.rightCols<3>() = -d_world;
  out.d_landmark = d_world;
  return out;
}

Status AdjustedResectionOptions::Check() const {
  if (!(huber_threshold > 0.0)) return MakeError(ErrorCode::kInvalidArgument, "resection options: huber_threshold must be > 0");
  if (!(rejection_chi2 > 0.0)) return MakeError(ErrorCode::kInvalidArgument, "resection options: rejection_chi2 must be > 0");
  if (max_iterations < 1) return MakeError(ErrorCode::kInvalidArgument, "resection options: max_iterations must be >= 1");
  if (!(step_tolerance > 0.0)) return MakeError(ErrorCode::kInvalidArgument, "resection options: step_tolerance must be > 0");
  if (exhaustive_max_landmarks < 3 || ransac_iterations < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "resection options: exhaustive_max_landmarks must be >= 3 and ransac_iterations >= 1");
  }
  if (!(start_inlier_sigma > 0.0)) return MakeError(ErrorCode::kInvalidArgument, "resection options: start_inlier_sigma must be > 0");
  if (!pan_axis_hint_in_plant.allFinite()) {
    return MakeError(ErrorCode::kInvalidArgument, "resection options: pan_axis_hint_in_plant must be finite");
  }
  if (!(min_bearing_separation >= 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "resection options: min_bearing_separation must be >= 0");
  }
  return Status::Ok();
}

std::string AdjustedResection::BriefReport() const {
  std::ostringstream os;
  int rejected = 0;
  for (const auto& r : residuals) rejected += r.rejected() ? 1 : 0;
  const Eigen::Vector3d c = plant_from_camera.translation;
  os << "adjusted resection: " << residuals.size() << " landmarks, " << rejected << " rejected, " << iterations
     << " iterations in " << solves << " solve(s), cost " << Fixed(final_cost, 3) << "; camera at (" << Fixed(c.x(), 4)
     << ", " << Fixed(c.y(), 4) << ", " << Fixed(c.z(), 4) << ") m, sigma xyz ("
     << Fixed(1e3 * std::sqrt(covariance(3, 3)), 2) << ", " << Fixed(1e3 * std::sqrt(covariance(4, 4)), 2) << ", "
     << Fixed(1e3 * std::sqrt(covariance(5, 5)), 2) << ") mm, sigma yaw "
     << Fixed(RadToDeg(std::sqrt(covariance(2, 2))), 4) << " deg";
  for (const auto& m : rejection_messages) os << "; " << m;
  return os.str();
}

const char* ToString(LandmarkRejection rejection) {
  switch (rejection) {
    case LandmarkRejection::kNone: return "none";
    case LandmarkRejection::kChiSquare: return "chi-square";
  }
  return "unknown";
}

std::string RejectionMessage(const LandmarkResidual& r) {
  switch (r.rejection) {
    case LandmarkRejection::kNone: return "";
    case LandmarkRejection::kChiSquare:
      return Name(r.id, r.tag_id) + " rejected: residual " + Fixed(RadToDeg(r.rejection_angle), 3) + " deg is " +
             Fixed(r.rejection_sigmas, 1) + " sigma (chi-square test at 0.1 %); it may have been bumped or misread";
  }
  return "";
}

Result<AdjustedResection> SolveAdjustedResection(const std::vector<LandmarkObservation>& ls,
                                                 const AdjustedResectionOptions& opt) {
  PS_RETURN_IF_ERROR(Validate(ls, opt));
  const std::vector<Prepared> prep = Prepare(ls);
  AdjustedResection result;
  result.residuals.resize(ls.size());
  for (size_t i = 0; i < ls.size(); ++i) {
    result.residuals[i].id = ls[i].id;
    result.residuals[i].tag_id = ls[i].tag_id;
  }
  auto state = StartState(ls, prep, opt, &result);
  if (!state.ok()) return state.error();
  auto outcome = AdjustAndReject(ls, prep, opt, &*state, &result);
  if (!outcome.ok()) return outcome.error();
  FinalResiduals(ls, prep, *state, &result);
  result.plant_from_camera = Rigid3d(state->rotation, state->centre);
  result.covariance = outcome->covariance;
  result.final_cost = outcome->cost;
  return result;
}

}  // namespace plantshadow
