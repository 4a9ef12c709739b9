// Bearings: unit direction vectors in the camera frame C from pan/tilt angles
// (the paper's Eq. 3) and from a pixel seen at a pan/tilt setting.
//
// Frames (docs/frames.md has the figure; tests hold every sign):
//   C  origin where the pan and tilt axes cross; +z along the pan axis pointing
//      away from the mount (down, for a ceiling camera); +x the direction of pan 0
//      at the horizon; +y = z × x, so positive pan turns from +x toward +y, to
//      the right in the image.
//   Tilt is the camera's own reading: 0 at the horizon, -pi/2 straight along +z
//   (down). The paper's polar angle is theta = tilt + pi/2, measured from +z.
//   V  the view at one (pan, tilt): origin at C's, +z the optical axis,
//      +x image right, +y image down (pixel u right, v down).
//
//   u(pan, theta) = (sin theta cos pan, sin theta sin pan, cos theta)   (Eq. 3)
//   camera_from_view = Rz(pan) * Ry(theta) * Rz(pi/2)
// so that the optical axis is u, image down points toward +z (down) at the
// horizon, and image right points toward increasing pan.
#pragma once

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

// A camera direction in the camera's own angles, radians.
struct PanTilt {
  double pan = 0.0;   // any value; the pan axis is endless
  double tilt = 0.0;  // 0 horizon, -pi/2 straight down
};

// The paper's polar angle theta from +z: tilt + pi/2.
inline double PolarAngle(double tilt) { return tilt + 1.5707963267948966; }

// Eq. 3: unit bearing of the optical axis at `pt`, in C.
Eigen::Vector3d BearingFromPanTilt(const PanTilt& pt);

// The pan/tilt whose optical axis is `bearing_in_camera` (any length > 0).
// Returns tilt in [-pi, 0] when the bearing is in the lower hemisphere; pan in (-pi, pi].
PanTilt PanTiltFromBearing(const Eigen::Vector3d& bearing_in_camera);

// Rotation C <- V at `pt` (translation is zero: V shares C's origin).
Eigen::Matrix3d CameraFromViewRotation(const PanTilt& pt);

// Pinhole intrinsics of one zoom step, pixels. Distortion (k1, k2 radial) is
// applied to normalised coordinates: x_d = x (1 + k1 r^2 + k2 r^4).
struct Intrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double k1 = 0.0;
  double k2 = 0.0;
  int width = 0;
  int height = 0;

  // An undistorted pinhole with square pixels and the principal point at the
  // image centre, ((width - 1) / 2, (height - 1) / 2) in pixel-centre coordinates.
  static Intrinsics CentredPinhole(double focal_px, int width = 1920, int height = 1080);

  Status Check() const;
};

// Unit ray in V through pixel (u, v), distortion removed.
Eigen::Vector3d ViewRayFromPixel(const Intrinsics& k, const Eigen::Vector2d& pixel);
// Pixel of a point in V (z > 0 required; returns false behind the camera).
bool ProjectToPixel(const Intrinsics& k, const Eigen::Vector3d& x_in_view, Eigen::Vector2d* pixel);

// Unit bearing in C of pixel (u, v) seen at `pt`: camera_from_view(pt) * ray.
Eigen::Vector3d BearingFromPixel(const PanTilt& pt, const Intrinsics& k, const Eigen::Vector2d& pixel);

}  // namespace plantshadow
