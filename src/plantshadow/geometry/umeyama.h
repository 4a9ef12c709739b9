// Umeyama alignment: min over s, R, t of sum_i |dst_i - (s R src_i + t)|^2.
//
// Closed form of S. Umeyama, "Least-squares estimation of transformation
// parameters between two point patterns", IEEE TPAMI 13(4), 1991, Eq. 40-42:
//   mu, sigma^2 the means and source variance, Sigma = 1/n sum (dst-mu_d)(src-mu_s)^T
//   = U D V^T, S = diag(1, 1, det(U V^T)), R = U S V^T,
//   s = tr(D S) / sigma_src^2 (or s = 1 without scale), t = mu_d - s R mu_s.
// Preconditions (checked, typed errors): n >= 3 finite points in each set, the
// source points not collinear (rank of the centred source >= 2). Fixed-size
// Eigen only, no allocation beyond the input; cross-checked against
// Eigen::umeyama in umeyama_test.cc.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

// dst = scale * rotation * src + translation.
struct UmeyamaAlignment {
  Rigid3d dst_from_src;  // rotation and translation (translation includes the scale's effect)
  double scale = 1.0;
  double rms_residual = 0.0;  // metres, sqrt(mean |dst_i - (s R src_i + t)|^2)

  Eigen::Vector3d operator*(const Eigen::Vector3d& src) const {
    return scale * (dst_from_src.rotation * src) + dst_from_src.translation;
  }
};

enum class UmeyamaScale { kFixedToOne, kEstimate };

Result<UmeyamaAlignment> AlignUmeyama(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                      UmeyamaScale scale_mode);

}  // namespace plantshadow
