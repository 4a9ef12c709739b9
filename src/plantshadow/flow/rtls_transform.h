// The RTLS frame -> plant frame transform, given or fitted from known points.
//
// Model (2D similarity; rigid when scale = 1):
//   x_in_plant = scale * R(yaw) * x_in_rtls + translation,  R(yaw) = [c -s; s c].
// Fit: min over scale, yaw, t of sum_i |p_i - (scale R(yaw) r_i + t)|^2 for RTLS
// positions r_i of known plant points p_i: S. Umeyama, IEEE TPAMI 13(4) 1991,
// computed by Eigen::umeyama. In the plane it equals, with centred points a_i = r_i - mean(r),
// b_i = p_i - mean(p):  yaw = atan2(sum a_i x b_i, sum a_i . b_i),
//   scale = sqrt((sum a.b)^2 + (sum a x b)^2) / sum |a_i|^2  (or 1),
//   t = mean(p) - scale R mean(r).
// Preconditions (typed errors): at least 2 points, all finite; the RTLS points
// not all at one place (spread < 1 mm) and the cross-covariance not zero (the
// plant points not all at one place), else the rotation is undetermined.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/flow/rtls_trace.h"

namespace plantshadow {

struct Similarity2d {
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  double yaw = 0.0;  // radians
  double scale = 1.0;

  Eigen::Vector2d operator*(const Eigen::Vector2d& x) const;
  bool IsIdentity() const { return translation.isZero(0.0) && yaw == 0.0 && scale == 1.0; }
};

Similarity2d Inverse(const Similarity2d& a_from_b);

struct FitPoint {
  std::string name;
  Eigen::Vector2d in_rtls = Eigen::Vector2d::Zero();
  Eigen::Vector2d in_plant = Eigen::Vector2d::Zero();
};

struct TransformFit {
  Similarity2d plant_from_rtls;
  double rms_residual = 0.0;  // metres
  double max_residual = 0.0;  // metres
  std::string worst_point;    // name of the point with max_residual
  int points = 0;
};

Result<TransformFit> FitPlantFromRtls(const std::vector<FitPoint>& points, bool estimate_scale);

// "x,y,yaw_deg" or "x,y,yaw_deg,scale" (metres, degrees) -> plant_from_rtls.
Result<Similarity2d> ParseTransformSpec(std::string_view spec);

// CSV with header name,rtls_x,rtls_y,plant_x,plant_y (metres); '#' lines skipped.
// Errors name the source and line.
Result<std::vector<FitPoint>> ParseFitPointsCsv(std::string_view text, const std::string& source);

// Every sample mapped through plant_from_rtls.
void TransformTrace(const Similarity2d& plant_from_rtls, RtlsTrace* trace);

}  // namespace plantshadow
