#include "plantshadow/plant/plant.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(MarkerSpec, QuadEdgeIsSixTenthsOfOuterFor52h13) {
  MarkerSpec m;
  m.size = 0.1;
  EXPECT_DOUBLE_EQ(m.QuadEdge(), 0.06);
  m.edge = TagSizeEdge::kBorder;
  EXPECT_DOUBLE_EQ(m.QuadEdge(), 0.1);
  m = MarkerSpec{"tag36h11", 0.2, TagSizeEdge::kOuter};
  EXPECT_DOUBLE_EQ(m.QuadEdge(), 0.16);
}

}  // namespace
}  // namespace plantshadow
