#include "plantshadow/geometry/axis_correction.h"

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

std::string PairName(size_t i) { return "pair " + std::to_string(i) + " (0-based)"; }

}  // namespace

AxisCorrection AxisCorrection::Paper() {
  AxisCorrection c;
  c.tilt_slope = 0.0132;
  c.tilt_bias = DegToRad(1.241);
  c.tilt_axis_offset = DegToRad(0.06);
  return c;
}

PanTilt AxisCorrection::TrueFromReported(const PanTilt& reported) const {
  const double pan1 = reported.pan + pan_offset;
  const double tilt1 = reported.tilt + tilt_slope * reported.tilt + tilt_bias + tilt_offset;
  if (tilt_axis_offset == 0.0) return {pan1, tilt1};
  const double theta1 = tilt1 + kHalfPi;
  const double cc = std::cos(tilt_axis_offset);
  const double sc = std::sin(tilt_axis_offset);
  // Direction in the frame Rz(pan1): (cc sin th1, sc, cc cos th1).
  const double x = cc * std::sin(theta1);
  const double z = cc * std::cos(theta1);
  const double theta_true = std::atan2(std::hypot(x, sc), z);
  return {pan1 + std::atan2(sc, x), theta_true - kHalfPi};
}

bool AxisCorrection::Reachable(const PanTilt& true_angles) const {
  const double theta = true_angles.tilt + kHalfPi;
  return std::abs(std::sin(theta)) >= std::abs(std::sin(tilt_axis_offset)) - 1e-15;
}

PanTilt AxisCorrection::ReportedFromTrue(const PanTilt& true_angles) const {
  double pan1 = true_angles.pan;
  double tilt1 = true_angles.tilt;
  if (tilt_axis_offset != 0.0) {
    // Invert cos th = cos c cos th1 and sin th = hypot(cos c sin th1, sin c),
    // choosing sin th1 >= 0; sin^2 th1 = (sin th - sin c)(sin th + sin c) / cos^2 c
    // keeps precision near the nadir.
    const double theta = true_angles.tilt + kHalfPi;
    const double cc = std::cos(tilt_axis_offset);
    const double sc = std::sin(tilt_axis_offset);
    const double st = std::abs(std::sin(theta));
    const double asc = std::abs(sc);
    const double prod = (st - asc) * (st + asc);
    const double sin_theta1 = prod > 0.0 ? std::sqrt(prod) / cc : 0.0;
    const double cos_theta1 = std::cos(theta) / cc;
    const double theta1 = std::atan2(sin_theta1, cos_theta1);
    pan1 = true_angles.pan - std::atan2(sc, cc * sin_theta1);
    tilt1 = theta1 - kHalfPi;
  }
  PanTilt reported;
  reported.pan = pan1 - pan_offset;
  reported.tilt = (tilt1 - tilt_bias - tilt_offset) / (1.0 + tilt_slope);
  return reported;
}

Status AxisCorrection::Check() const {
  const double values[] = {tilt_slope, tilt_bias, tilt_offset, pan_offset, tilt_axis_offset};
  for (double v : values) {
    if (!std::isfinite(v)) {
      return MakeError(ErrorCode::kInvalidArgument, "axis correction: every term must be finite (a NaN or inf was given)");
    }
  }
  if (!(std::abs(tilt_slope) < 0.5)) {
    return MakeError(ErrorCode::kInvalidArgument, "axis correction: tilt slope a = " + std::to_string(tilt_slope) +
                                                      " is implausible; expected |a| < 0.5 (the paper's is 0.0132)");
  }
  if (!(std::abs(tilt_axis_offset) < DegToRad(10.0))) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "axis correction: tilt-axis offset " + std::to_string(RadToDeg(tilt_axis_offset)) +
                         " deg is implausible; expected |c| < 10 deg (the paper's is 0.06 deg)");
  }
  return Status::Ok();
}

Result<AxisCorrectionFit> FitTiltCorrection(const std::vector<std::pair<double, double>>& set_and_reference_tilt) {
  const size_t n = set_and_reference_tilt.size();
  if (n < 2) {
    return MakeError(ErrorCode::kDegenerate, "tilt correction fit: needs at least 2 (set, reference) tilt pairs, got " +
                                                 std::to_string(n));
  }
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd y(n);
  double min_set = set_and_reference_tilt[0].first;
  double max_set = min_set;
  for (size_t i = 0; i < n; ++i) {
    const auto& [set, ref] = set_and_reference_tilt[i];
    if (!std::isfinite(set) || !std::isfinite(ref)) {
      return MakeError(ErrorCode::kInvalidArgument, "tilt correction fit: " + PairName(i) + " has a non-finite angle");
    }
    a(static_cast<Eigen::Index>(i), 0) = set;
    a(static_cast<Eigen::Index>(i), 1) = 1.0;
    y(static_cast<Eigen::Index>(i)) = ref - set;
    min_set = std::min(min_set, set);
    max_set = std::max(max_set, set);
  }
  if (!(max_set - min_set > 1e-9)) {
    return MakeError(ErrorCode::kDegenerate,
                     "tilt correction fit: all set tilt angles are equal; a slope needs at least two different angles");
  }
  const Eigen::Vector2d ab = a.colPivHouseholderQr().solve(y);
  AxisCorrectionFit fit;
  fit.tilt_slope = ab(0);
  fit.tilt_bias = ab(1);
  fit.residual_rms = std::sqrt((a * ab - y).squaredNorm() / static_cast<double>(n));
  fit.num_pairs = static_cast<int>(n);
  return fit;
}

Result<PanOffsetFit> FitPanOffset(const std::vector<std::pair<double, double>>& set_and_reference_pan) {
  const size_t n = set_and_reference_pan.size();
  if (n == 0) {
    return MakeError(ErrorCode::kDegenerate, "pan offset fit: needs at least 1 (set, reference) pan pair, got none");
  }
  double s = 0.0;
  double c = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const auto& [set, ref] = set_and_reference_pan[i];
    if (!std::isfinite(set) || !std::isfinite(ref)) {
      return MakeError(ErrorCode::kInvalidArgument, "pan offset fit: " + PairName(i) + " has a non-finite angle");
    }
    s += std::sin(ref - set);
    c += std::cos(ref - set);
  }
  const double centre = std::atan2(s, c);
  double sum = 0.0;
  for (const auto& [set, ref] : set_and_reference_pan) sum += WrapAngle(ref - set - centre);
  const double mean = sum / static_cast<double>(n);
  double ss = 0.0;
  for (const auto& [set, ref] : set_and_reference_pan) {
    const double r = WrapAngle(ref - set - centre) - mean;
    ss += r * r;
  }
  PanOffsetFit fit;
  fit.pan_offset = WrapAngle(centre + mean);
  fit.residual_rms = std::sqrt(ss / static_cast<double>(n));
  fit.num_pairs = static_cast<int>(n);
  return fit;
}

}  // namespace plantshadow
