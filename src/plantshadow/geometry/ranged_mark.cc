#include "plantshadow/geometry/ranged_mark.h"

#include <cmath>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/adjusted_resection.h"

namespace plantshadow {

double RangedMarkEstimate::SigmaZ() const { return std::sqrt(covariance_xyz(2, 2)); }

Result<TagRange> RangeFromQuad(const std::array<Eigen::Vector3d, 4>& corners, const Eigen::Vector3d& centre,
                               const Eigen::Vector3d& normal, double quad_edge, double focal_px, double pixel_sigma) {
  if (!centre.allFinite() || !normal.allFinite() || !(quad_edge > 0.0) || !(focal_px > 0.0) ||
      !(pixel_sigma >= 0.0) || !std::isfinite(quad_edge) || !std::isfinite(focal_px) ||
      std::abs(centre.norm() - 1.0) > 1e-6 || std::abs(normal.norm() - 1.0) > 1e-6)
    return MakeError(ErrorCode::kInvalidArgument,
                     "tag range: finite unit bearing and normal, edge > 0 m, focal length > 0 px, pixel σ >= 0 expected");
  const double nc = normal.dot(centre);
  std::array<Eigen::Vector3d, 4> x;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < 4; ++i) {
    const double ni = normal.dot(corners[i]);
    if (!corners[i].allFinite() || std::abs(ni) < 1e-9 || nc / ni <= 0.0)
      return MakeError(ErrorCode::kDegenerate, "tag range: a corner ray misses the tag's plane");
    x[i] = (nc / ni) * corners[i];
    mean += x[i] / 4.0;
  }
  // The extent across the view (perpendicular to the ray and the normal): a tilt
  // of the tag's plane changes it only to second order, the foreshortened extent
  // along the view to first (by tilt * tan of the viewing angle).
  Eigen::Vector3d across = normal.cross(centre);
  if (across.norm() < 1e-9) across = normal.unitOrthogonal();  // seen face-on: any in-plane axis
  across.normalize();
  double sum2 = 0.0;
  for (const Eigen::Vector3d& xi : x) sum2 += std::pow(across.dot(xi - mean), 2);
  const double s_across = std::sqrt(sum2);  // = the edge at r = 1 for a square of any in-plane rotation
  std::array<double, 6> lengths;
  for (size_t i = 0; i < 4; ++i) lengths[i] = (x[(i + 1) % 4] - x[i]).norm();
  lengths[4] = (x[2] - x[0]).norm() / std::sqrt(2.0);
  lengths[5] = (x[3] - x[1]).norm() / std::sqrt(2.0);
  double s = 0.0;
  for (double l : lengths) s += l / 6.0;
  double spread = 0.0;
  for (double l : lengths) spread += (l - s) * (l - s) / 6.0;
  if (!(s_across > 0.0)) return MakeError(ErrorCode::kDegenerate, "tag range: the quad has no extent");
  TagRange out;
  out.range = quad_edge / s_across;
  // Four corner coordinates across, each with σ_px / f: σ_s / s = σ_px / (f s).
  out.relative_sigma = pixel_sigma / (focal_px * s_across);
  out.shape_residual = std::sqrt(spread) / s;
  return out;
}

namespace {

// The estimate for the perturbed parameters p = [dtheta(3), dc(3), du(2), dr, dz].
struct RangedRaySolution {
  Eigen::Vector3d x;
  double yaw;
};

Result<RangedRaySolution> SolveRangedRay(const CameraPoseWithCovariance& camera, const RangedMarkInput& in,
                          const Eigen::Matrix<double, 3, 2>& tangent, const Eigen::Matrix<double, 10, 1>& p) {
  const Eigen::Vector3d dtheta = p.segment<3>(0);
  const double angle = dtheta.norm();
  const Eigen::Matrix3d exp =
      angle > 0 ? Eigen::AngleAxisd(angle, dtheta / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d r = exp * camera.plant_from_camera.RotationMatrix();
  const Eigen::Vector3d c = camera.plant_from_camera.translation + p.segment<3>(3);
  const Eigen::Vector3d u = (in.bearing_in_camera + tangent * p.segment<2>(6)).normalized();
  const Eigen::Vector3d w = r * u;
  double info = 0.0;
  double weighted = 0.0;
  if (in.range) {
    const double s2 = in.sigma_range * in.sigma_range;
    const double wr = s2 > 0 ? 1.0 / s2 : 1e30;
    info += wr;
    weighted += wr * (*in.range + p(8));
  }
  if (in.sigma_prior_height) {
    if (std::abs(w.z()) < 1e-9)
      return MakeError(ErrorCode::kDegenerate, "mark: the ray is parallel to the horizontal plane of its height prior");
    const double sp = *in.sigma_prior_height / std::abs(w.z());
    const double wp = sp > 0 ? 1.0 / (sp * sp) : 1e30;
    info += wp;
    weighted += wp * (in.prior_height + p(9) - c.z()) / w.z();
  }
  const double range = weighted / info;
  if (!(range > 0.0)) return MakeError(ErrorCode::kDegenerate, "mark: its height prior lies behind the camera along this ray");
  return RangedRaySolution{c + range * w, in.marker_yaw_in_plant + dtheta.z()};
}

}  // namespace

Result<RangedMarkEstimate> MarkFromRangeAndPrior(const CameraPoseWithCovariance& camera, const RangedMarkInput& in) {
  const Eigen::Vector3d& u = in.bearing_in_camera;
  if (!u.allFinite() || std::abs(u.norm() - 1.0) > 1e-6 || !std::isfinite(in.prior_height) ||
      !std::isfinite(in.marker_yaw_in_plant))
    return MakeError(ErrorCode::kInvalidArgument, "mark: finite unit bearing, height and yaw expected");
  for (double s : {in.sigma_pan, in.sigma_tilt, in.sigma_range, in.sigma_marker_yaw,
                   in.sigma_prior_height.value_or(0.0)})
    if (!(s >= 0.0) || !std::isfinite(s)) return MakeError(ErrorCode::kInvalidArgument, "mark: σ must be finite and >= 0");
  if (in.range && !(*in.range > 0.0 && std::isfinite(*in.range)))
    return MakeError(ErrorCode::kInvalidArgument, "mark: the range must be finite and > 0");
  if (!in.range && !in.sigma_prior_height)
    return MakeError(ErrorCode::kInvalidArgument, "mark: neither a range nor a height prior");
  const BearingTangent tangent = TangentOfBearing(u, in.sigma_pan, in.sigma_tilt);
  const Eigen::Matrix<double, 10, 1> zero = Eigen::Matrix<double, 10, 1>::Zero();
  auto centre = SolveRangedRay(camera, in, tangent.basis, zero);
  if (!centre.ok()) return centre.error();
  // Parameter covariance: the camera block, the bearing, the range, the prior.
  Eigen::Matrix<double, 10, 10> cov = Eigen::Matrix<double, 10, 10>::Zero();
  cov.topLeftCorner<6, 6>() = camera.covariance;
  cov(6, 6) = tangent.sigma(0) * tangent.sigma(0);
  cov(7, 7) = tangent.sigma(1) * tangent.sigma(1);
  cov(8, 8) = in.range ? in.sigma_range * in.sigma_range : 0.0;
  cov(9, 9) = in.sigma_prior_height ? *in.sigma_prior_height * *in.sigma_prior_height : 0.0;
  // d(x, y, z, yaw) / dp by central differences (the estimate is smooth in p).
  Eigen::Matrix<double, 4, 10> jac;
  const double steps[10] = {1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-4, 1e-6, 1e-6, 1e-4, 1e-4};
  for (int k = 0; k < 10; ++k) {
    Eigen::Matrix<double, 10, 1> dp = zero;
    dp(k) = steps[k];
    auto plus = SolveRangedRay(camera, in, tangent.basis, dp);
    auto minus = SolveRangedRay(camera, in, tangent.basis, -dp);
    if (!plus.ok() || !minus.ok()) return MakeError(ErrorCode::kDegenerate, "mark: the estimate is not smooth here");
    jac.block<3, 1>(0, k) = (plus->x - minus->x) / (2.0 * steps[k]);
    jac(3, k) = (plus->yaw - minus->yaw) / (2.0 * steps[k]);
  }
  const Eigen::Matrix4d full = jac * cov * jac.transpose();
  RangedMarkEstimate out;
  out.covariance_xyz = full.topLeftCorner<3, 3>();
  out.planar.position = centre->x;
  out.planar.yaw = WrapAngle(centre->yaw);
  const int idx[3] = {0, 1, 3};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out.planar.covariance(a, b) = full(idx[a], idx[b]);
  out.planar.covariance(2, 2) += in.sigma_marker_yaw * in.sigma_marker_yaw;
  return out;
}

}  // namespace plantshadow
