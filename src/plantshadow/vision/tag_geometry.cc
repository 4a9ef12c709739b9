#include "plantshadow/vision/tag_geometry.h"

#include "plantshadow/core/error.h"

namespace plantshadow {

Eigen::Vector3d TagPointFromIdeal(double quad_edge, const Eigen::Vector2d& ideal) {
  PS_CHECK(quad_edge > 0, "quad edge must be positive");
  return Eigen::Vector3d(0.5 * quad_edge * ideal.x(), -0.5 * quad_edge * ideal.y(), 0.0);
}

std::array<Eigen::Vector3d, 4> QuadCornersInTag(double quad_edge) {
  static const Eigen::Vector2d kIdeal[4] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
  std::array<Eigen::Vector3d, 4> corners;
  for (size_t i = 0; i < 4; ++i) corners[i] = TagPointFromIdeal(quad_edge, kIdeal[i]);
  return corners;
}

}  // namespace plantshadow
