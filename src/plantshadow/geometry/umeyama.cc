#include "plantshadow/geometry/umeyama.h"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace plantshadow {

Result<UmeyamaAlignment> AlignUmeyama(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                      UmeyamaScale scale_mode) {
  if (src.size() != dst.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "umeyama: " + std::to_string(src.size()) + " source points but " +
                                                      std::to_string(dst.size()) + " destination points");
  }
  if (src.size() < 3) {
    return MakeError(ErrorCode::kDegenerate,
                     "umeyama: need at least 3 point pairs, got " + std::to_string(src.size()));
  }
  const double n = static_cast<double>(src.size());
  Eigen::Vector3d mu_src = Eigen::Vector3d::Zero();
  Eigen::Vector3d mu_dst = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    if (!src[i].allFinite() || !dst[i].allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument, "umeyama: point pair " + std::to_string(i) + " is not finite");
    }
    mu_src += src[i];
    mu_dst += dst[i];
  }
  mu_src /= n;
  mu_dst /= n;
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d src_scatter = Eigen::Matrix3d::Zero();
  double var_src = 0.0;
  for (size_t i = 0; i < src.size(); ++i) {
    const Eigen::Vector3d a = src[i] - mu_src;
    const Eigen::Vector3d b = dst[i] - mu_dst;
    sigma += b * a.transpose();
    src_scatter += a * a.transpose();
    var_src += a.squaredNorm();
  }
  sigma /= n;
  var_src /= n;
  // Collinear (or coincident) source points leave the rotation about their line free.
  const Eigen::Vector3d scatter_eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(src_scatter).eigenvalues();
  if (!(scatter_eig(1) > 1e-12 * std::max(1.0, scatter_eig(2)))) {
    return MakeError(ErrorCode::kDegenerate, "umeyama: the source points are collinear or coincident");
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s_diag(1.0, 1.0, 1.0);
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) s_diag(2) = -1.0;
  const Eigen::Matrix3d rotation = svd.matrixU() * s_diag.asDiagonal() * svd.matrixV().transpose();
  UmeyamaAlignment out;
  out.scale = scale_mode == UmeyamaScale::kEstimate ? svd.singularValues().dot(s_diag) / var_src : 1.0;
  out.dst_from_src = Rigid3d(rotation, mu_dst - out.scale * (rotation * mu_src));
  double sq = 0.0;
  for (size_t i = 0; i < src.size(); ++i) sq += (dst[i] - out * src[i]).squaredNorm();
  out.rms_residual = std::sqrt(sq / n);
  return out;
}

}  // namespace plantshadow
