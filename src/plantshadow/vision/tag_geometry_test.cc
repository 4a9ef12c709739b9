#include "plantshadow/vision/tag_geometry.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(TagGeometryTest, CornersInDetectorOrder) {
  MarkerSpec spec;
  spec.family = "tagStandard52h13";
  spec.size = 0.2;  // outer edge: the quad is 6 of 10 cells
  spec.edge = TagSizeEdge::kOuter;
  const auto c = QuadCornersInTag(spec);
  const double h = 0.06;
  EXPECT_TRUE(c[0].isApprox(Eigen::Vector3d(-h, -h, 0)));  // bottom-left
  EXPECT_TRUE(c[1].isApprox(Eigen::Vector3d(h, -h, 0)));   // bottom-right
  EXPECT_TRUE(c[2].isApprox(Eigen::Vector3d(h, h, 0)));    // top-right
  EXPECT_TRUE(c[3].isApprox(Eigen::Vector3d(-h, h, 0)));   // top-left
  // Counter-clockwise about +z.
  EXPECT_GT((c[1] - c[0]).cross(c[2] - c[1]).z(), 0);
}

TEST(TagGeometryTest, IdealToTagFlipsB) {
  const Eigen::Vector3d p = TagPointFromIdeal(0.1, Eigen::Vector2d(0.5, 0.5));
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(0.025, -0.025, 0)));
  EXPECT_TRUE(TagPointFromIdeal(0.1, Eigen::Vector2d(0, 0)).isZero());
}

}  // namespace
}  // namespace plantshadow
