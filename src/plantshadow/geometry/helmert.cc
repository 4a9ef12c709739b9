#include "plantshadow/geometry/helmert.h"

#include <array>
#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Dense>

namespace plantshadow {
namespace {

std::string PointName(const std::vector<HelmertPointPair>& pairs, size_t i) {
  if (!pairs[i].id.empty()) return "point '" + pairs[i].id + "'";
  return "point " + std::to_string(i) + " (0-based)";
}

std::string AllNames(const std::vector<HelmertPointPair>& pairs) {
  std::string s;
  for (size_t i = 0; i < pairs.size(); ++i) s += (i ? ", " : "") + PointName(pairs, i);
  return s;
}

// Orthonormal right-handed triad of the triangle (a, b, c): columns e1, e2, e3.
Eigen::Matrix3d Triad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = (b - a).normalized();
  const Eigen::Vector3d e3 = e1.cross(c - a).normalized();
  Eigen::Matrix3d t;
  t.col(0) = e1;
  t.col(1) = e3.cross(e1);
  t.col(2) = e3;
  return t;
}

// Indices of three points spanning a large triangle: the point farthest from
// the centroid, the point farthest from it, the point farthest from their line.
std::array<size_t, 3> WideTriangle(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : x) centroid += p;
  centroid /= static_cast<double>(x.size());
  size_t i0 = 0;
  for (size_t i = 1; i < x.size(); ++i)
    if ((x[i] - centroid).squaredNorm() > (x[i0] - centroid).squaredNorm()) i0 = i;
  size_t i1 = i0 == 0 ? 1 : 0;
  for (size_t i = 0; i < x.size(); ++i)
    if ((x[i] - x[i0]).squaredNorm() > (x[i1] - x[i0]).squaredNorm()) i1 = i;
  const Eigen::Vector3d dir = (x[i1] - x[i0]).normalized();
  size_t i2 = 0;
  double best = -1.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double d = (x[i] - x[i0]).cross(dir).squaredNorm();
    if (i != i0 && i != i1 && d > best) {
      best = d;
      i2 = i;
    }
  }
  return {i0, i1, i2};
}

Status CheckSpread(const std::vector<Eigen::Vector3d>& x, const std::vector<HelmertPointPair>& pairs,
                   const char* frame, double tolerance) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : x) centroid += p;
  centroid /= static_cast<double>(x.size());
  Eigen::MatrixXd centred(3, static_cast<Eigen::Index>(x.size()));
  for (size_t i = 0; i < x.size(); ++i) centred.col(static_cast<Eigen::Index>(i)) = x[i] - centroid;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const Eigen::VectorXd s = svd.singularValues();
  if (!(s(0) > 1e-12 * (1.0 + centroid.norm()))) {
    return MakeError(ErrorCode::kDegenerate,
                     std::string("Helmert fit: all points coincide in the ") + frame + " frame: " + AllNames(pairs));
  }
  if (!(s(1) > tolerance * s(0))) {
    return MakeError(ErrorCode::kDegenerate, std::string("Helmert fit: the points are collinear in the ") + frame +
                                                 " frame, so the rotation about their line is undetermined: " +
                                                 AllNames(pairs) + "; expected at least 3 points not on one line");
  }
  return Status::Ok();
}

// Residual of one pair; params = (Delta x, y, z, m, w x, y, z), R = Exp(w) * R0
// with R0 already applied to `x_in_source_r0`.
struct HelmertResidual {
  Eigen::Vector3d x_in_source_r0;
  Eigen::Vector3d x_in_target;

  template <typename T>
  bool operator()(const T* params, T* residual) const {
    const T p[3] = {T(x_in_source_r0.x()), T(x_in_source_r0.y()), T(x_in_source_r0.z())};
    T q[3];
    ceres::AngleAxisRotatePoint(params + 4, p, q);
    for (int k = 0; k < 3; ++k) residual[k] = T(x_in_target(k)) - (params[k] + params[3] * q[k]);
    return true;
  }
};

}  // namespace

Sim3d Inverse(const Sim3d& a_from_b) {
  const Eigen::Quaterniond inv = a_from_b.rotation.conjugate();
  return Sim3d(1.0 / a_from_b.scale, inv, -(inv * a_from_b.translation) / a_from_b.scale);
}

Sim3d operator*(const Sim3d& a_from_b, const Sim3d& b_from_c) {
  return Sim3d(a_from_b.scale * b_from_c.scale, a_from_b.rotation * b_from_c.rotation,
               a_from_b.scale * (a_from_b.rotation * b_from_c.translation) + a_from_b.translation);
}

Eigen::Matrix3d RotationFromHelmertAngles(const Eigen::Vector3d& abg) {
  return RotZ(abg.z()) * RotY(abg.y()) * RotX(abg.x());
}

Eigen::Vector3d HelmertAnglesFromRotation(const Eigen::Matrix3d& r) {
  // r = Rz(g) Ry(b) Rx(a): r20 = -sin b, r21 = cos b sin a, r22 = cos b cos a,
  // r10 = sin g cos b, r00 = cos g cos b.
  const double beta = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  if (std::hypot(r(0, 0), r(1, 0)) < 1e-12) {
    // Gimbal lock: only gamma -+ alpha is determined; set alpha = 0.
    return {0.0, beta, std::atan2(-r(0, 1), r(1, 1))};
  }
  return {std::atan2(r(2, 1), r(2, 2)), beta, std::atan2(r(1, 0), r(0, 0))};
}

Status HelmertOptions::Check() const {
  if (max_iterations < 1) return MakeError(ErrorCode::kInvalidArgument, "Helmert options: max_iterations must be >= 1");
  if (!(function_tolerance >= 0.0) || !(parameter_tolerance >= 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "Helmert options: tolerances must be >= 0");
  }
  if (!(collinearity_tolerance > 0.0 && collinearity_tolerance < 1.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "Helmert options: collinearity_tolerance must be in (0, 1)");
  }
  return Status::Ok();
}

Result<HelmertFit> EstimateHelmert(const std::vector<HelmertPointPair>& pairs, const HelmertOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  if (pairs.size() < 3) {
    return MakeError(ErrorCode::kDegenerate, "Helmert fit: needs at least 3 point pairs, got " +
                                                 std::to_string(pairs.size()));
  }
  std::vector<Eigen::Vector3d> src;
  std::vector<Eigen::Vector3d> tgt;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!pairs[i].x_in_source.allFinite() || !pairs[i].x_in_target.allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument, "Helmert fit: " + PointName(pairs, i) +
                                                        " has a non-finite coordinate (NaN or inf)");
    }
    src.push_back(pairs[i].x_in_source);
    tgt.push_back(pairs[i].x_in_target);
  }
  PS_RETURN_IF_ERROR(CheckSpread(src, pairs, "source", options.collinearity_tolerance));
  PS_RETURN_IF_ERROR(CheckSpread(tgt, pairs, "target", options.collinearity_tolerance));

  // Initial values.
  const auto [i0, i1, i2] = WideTriangle(src);
  const Eigen::Matrix3d r0 = Triad(tgt[i0], tgt[i1], tgt[i2]) * Triad(src[i0], src[i1], src[i2]).transpose();
  Eigen::Vector3d cs = Eigen::Vector3d::Zero();
  Eigen::Vector3d ct = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    cs += src[i];
    ct += tgt[i];
  }
  cs /= static_cast<double>(src.size());
  ct /= static_cast<double>(src.size());
  double ss = 0.0;
  double st = 0.0;
  for (size_t i = 0; i < src.size(); ++i) {
    ss += (src[i] - cs).squaredNorm();
    st += (tgt[i] - ct).squaredNorm();
  }
  const double m0 = std::sqrt(st / ss);
  const Eigen::Vector3d delta0 = ct - m0 * (r0 * cs);

  double params[7] = {delta0.x(), delta0.y(), delta0.z(), m0, 0.0, 0.0, 0.0};
  ceres::Problem problem;
  for (size_t i = 0; i < src.size(); ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<HelmertResidual, 3, 7>(
                                 new HelmertResidual{r0 * src[i], tgt[i]}),
                             nullptr, params);
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.gradient_tolerance = 1e-20;
  solver_options.logging_type = ceres::SILENT;
  solver_options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (!(params[3] > 0.0) || !std::isfinite(params[3])) {
    return MakeError(ErrorCode::kDegenerate, "Helmert fit: the least-squares scale is not positive (" +
                                                 std::to_string(params[3]) +
                                                 "); the point sets are not related by a similarity");
  }
  const Eigen::Vector3d w(params[4], params[5], params[6]);
  const double angle = w.norm();
  const Eigen::Matrix3d dr =
      angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();

  HelmertFit fit;
  fit.target_from_source = Sim3d(params[3], Eigen::Matrix3d(dr * r0), Eigen::Vector3d(params[0], params[1], params[2]));
  fit.alpha_beta_gamma = HelmertAnglesFromRotation(fit.target_from_source.RotationMatrix());
  double sum = 0.0;
  for (size_t i = 0; i < src.size(); ++i) {
    fit.residuals.push_back(tgt[i] - fit.target_from_source * src[i]);
    sum += fit.residuals.back().squaredNorm();
  }
  fit.rms = std::sqrt(sum / static_cast<double>(src.size()));
  fit.iterations = static_cast<int>(summary.iterations.size());
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  return fit;
}

Eigen::Vector3d PositionVectorTransform::operator*(const Eigen::Vector3d& x) const {
  Eigen::Matrix3d r;
  r << 1.0, -rotation.z(), rotation.y(),  //
      rotation.z(), 1.0, -rotation.x(),   //
      -rotation.y(), rotation.x(), 1.0;
  return translation + (1.0 + scale_ppm * 1e-6) * (r * x);
}

Sim3d PositionVectorTransform::ToSim3() const {
  const double angle = rotation.norm();
  const Eigen::Matrix3d r =
      angle > 0.0 ? Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  return Sim3d(1.0 + scale_ppm * 1e-6, r, translation);
}

}  // namespace plantshadow
