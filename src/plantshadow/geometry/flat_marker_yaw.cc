#include "plantshadow/geometry/flat_marker_yaw.h"

#include <cmath>

#include "plantshadow/geometry/tag_yaw.h"

namespace plantshadow {

Result<double> FlatMarkerYaw(const std::array<Eigen::Vector3d, 4>& corner_bearings_in_camera,
                             const Rigid3d& plant_from_camera, double height, double quad_edge) {
  const std::array<Eigen::Vector2d, 4> in_tag = ApriltagCornersInTag(quad_edge);
  const Eigen::Vector3d& c = plant_from_camera.translation;
  std::array<Eigen::Vector2d, 4> in_plant;
  for (size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d w = plant_from_camera.rotation * corner_bearings_in_camera[i];
    const double s = std::abs(w.z()) > 1e-12 ? (height - c.z()) / w.z() : -1.0;
    if (!(s > 0.0) || !std::isfinite(s))
      return MakeError(ErrorCode::kDegenerate,
                       "flat marker yaw: the ray of corner " + std::to_string(i) + " does not reach the marker plane");
    in_plant[i] = (c + s * w).head<2>();
  }
  Eigen::Vector2d mean_tag = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean_plant = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < 4; ++i) {
    mean_tag += in_tag[i] / 4.0;
    mean_plant += in_plant[i] / 4.0;
  }
  double cross = 0.0;
  double dot = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = in_tag[i] - mean_tag;
    const Eigen::Vector2d b = in_plant[i] - mean_plant;
    cross += a.x() * b.y() - a.y() * b.x();
    dot += a.dot(b);
  }
  return std::atan2(cross, dot);
}

}  // namespace plantshadow
