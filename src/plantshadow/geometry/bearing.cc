#include "plantshadow/geometry/bearing.h"

#include <cmath>
#include <string>

namespace plantshadow {

Eigen::Vector3d BearingFromPanTilt(const PanTilt& pt) {
  const double theta = PolarAngle(pt.tilt);
  return {std::sin(theta) * std::cos(pt.pan), std::sin(theta) * std::sin(pt.pan), std::cos(theta)};
}

PanTilt PanTiltFromBearing(const Eigen::Vector3d& bearing_in_camera) {
  const Eigen::Vector3d u = bearing_in_camera.normalized();
  const double theta = std::atan2(std::hypot(u.x(), u.y()), u.z());
  PanTilt pt;
  pt.pan = std::atan2(u.y(), u.x());
  pt.tilt = theta - 1.5707963267948966;
  return pt;
}

Eigen::Matrix3d CameraFromViewRotation(const PanTilt& pt) {
  return RotZ(pt.pan) * RotY(PolarAngle(pt.tilt)) * RotZ(1.5707963267948966);
}

Intrinsics Intrinsics::CentredPinhole(double focal_px, int width, int height) {
  Intrinsics k;
  k.fx = k.fy = focal_px;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  k.width = width;
  k.height = height;
  return k;
}

Status Intrinsics::Check() const {
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "intrinsics: focal lengths fx, fy must be finite and > 0 pixels (got " + std::to_string(fx) +
                         ", " + std::to_string(fy) + ")");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(k1) || !std::isfinite(k2)) {
    return MakeError(ErrorCode::kInvalidArgument, "intrinsics: principal point and distortion must be finite");
  }
  if (width <= 0 || height <= 0) {
    return MakeError(ErrorCode::kInvalidArgument, "intrinsics: image width and height must be > 0 pixels");
  }
  return Status::Ok();
}

Eigen::Vector3d ViewRayFromPixel(const Intrinsics& k, const Eigen::Vector2d& pixel) {
  const double xd = (pixel.x() - k.cx) / k.fx;
  const double yd = (pixel.y() - k.cy) / k.fy;
  double x = xd;
  double y = yd;
  if (k.k1 != 0.0 || k.k2 != 0.0) {
    // Fixed-point inversion of the radial model; converges for the mild
    // distortion of a PTZ zoom lens in a few iterations.
    for (int i = 0; i < 20; ++i) {
      const double r2 = x * x + y * y;
      const double f = 1.0 + k.k1 * r2 + k.k2 * r2 * r2;
      x = xd / f;
      y = yd / f;
    }
  }
  return Eigen::Vector3d(x, y, 1.0).normalized();
}

bool ProjectToPixel(const Intrinsics& k, const Eigen::Vector3d& x_in_view, Eigen::Vector2d* pixel) {
  if (!(x_in_view.z() > 0.0)) return false;
  double x = x_in_view.x() / x_in_view.z();
  double y = x_in_view.y() / x_in_view.z();
  const double r2 = x * x + y * y;
  const double f = 1.0 + k.k1 * r2 + k.k2 * r2 * r2;
  x *= f;
  y *= f;
  *pixel = {k.fx * x + k.cx, k.fy * y + k.cy};
  return true;
}

Eigen::Vector3d BearingFromPixel(const PanTilt& pt, const Intrinsics& k, const Eigen::Vector2d& pixel) {
  return CameraFromViewRotation(pt) * ViewRayFromPixel(k, pixel);
}

}  // namespace plantshadow
