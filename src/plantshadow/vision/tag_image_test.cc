#include "plantshadow/vision/tag_image.h"

#include "plantshadow/plant/plant_file.h"
#include "plantshadow/vision/tag_family.h"

#include <apriltag/apriltag.h>

#include <cstdlib>

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(TagFamilyTest, RegistryHoldsEveryShippedFamily) {
  EXPECT_EQ(TagFamilyNames().size(), 9u);
  for (const auto& name : TagFamilyNames()) {
    auto f = TagFamily::Create(name);
    ASSERT_TRUE(f.ok()) << name;
    EXPECT_EQ(f->layout().name, name);
    EXPECT_EQ(static_cast<int>(f->data_cells().size()), f->layout().num_bits);
  }
  auto missing = TagFamily::Create("tag99h1");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("tag36h11"), std::string::npos);
}

TEST(TagFamilyTest, StandardLayoutFacts) {
  auto l = GetTagFamilyLayout("tagStandard52h13");
  ASSERT_TRUE(l.ok());
  EXPECT_EQ(l->total_width, 10);
  EXPECT_EQ(l->width_at_border, 6);
  EXPECT_TRUE(l->reversed_border);
  EXPECT_EQ(l->num_bits, 52);
  EXPECT_EQ(l->num_codes, 48714);
  EXPECT_EQ(l->min_hamming, 13);
  auto t = GetTagFamilyLayout("tag36h11");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->total_width, 10);
  EXPECT_EQ(t->width_at_border, 8);
  EXPECT_FALSE(t->reversed_border);
  EXPECT_EQ(t->num_codes, 587);
}

TEST(TagFamilyTest, MovedFamilyKeepsItsData) {
  auto f = TagFamily::Create("tag36h11");
  ASSERT_TRUE(f.ok());
  const std::uint64_t code = f->code(10);
  TagFamily g = std::move(f).value();
  EXPECT_EQ(g.code(10), code);
  TagFamily h = std::move(g);
  h = TagFamily::Create("tag16h5").value();
  EXPECT_EQ(h.layout().name, "tag16h5");
}

// Our bitmap equals libapriltag's apriltag_to_image except that no-data
// corner cells outside the border rings are white here (black there).
TEST(TagImageTest, MatchesLibapriltagRendering) {
  for (const auto& name : TagFamilyNames()) {
    auto family = TagFamily::Create(name);
    ASSERT_TRUE(family.ok());
    const TagFamilyLayout& l = family->layout();
    for (int id : {0, 1, l.num_codes / 2, l.num_codes - 1}) {
      auto ours = RenderTagImage(*family, id);
      ASSERT_TRUE(ours.ok());
      ASSERT_EQ(ours->rows, l.total_width);
      ASSERT_EQ(ours->cols, l.total_width);
      ASSERT_EQ(ours->type(), CV_8UC1);
      image_u8_t* theirs = apriltag_to_image(family->native(), id);
      ASSERT_NE(theirs, nullptr);
      const int b = (l.total_width - l.width_at_border) / 2 - 1;  // the ring outside the quad
      int differing = 0;
      for (int r = 0; r < l.total_width; ++r) {
        for (int c = 0; c < l.total_width; ++c) {
          const int mine = ours->at<unsigned char>(r, c);
          const int lib = theirs->buf[r * theirs->stride + c];
          ASSERT_TRUE(mine == 0 || mine == 255);
          if (mine != lib) {
            ++differing;
            const bool outside_rings = r < b || c < b || r >= l.total_width - b || c >= l.total_width - b;
            EXPECT_TRUE(outside_rings && mine == 255 && lib == 0) << name << " id " << id << " cell " << c << "," << r;
          }
        }
      }
      if (name.rfind("tagCircle", 0) != 0) {
        EXPECT_EQ(differing, 0) << name;
      }
      // Debian's libapriltag does not export image_u8_destroy; image_u8_create allocates with calloc.
      free(theirs->buf);
      free(theirs);
    }
  }
}

TEST(TagImageTest, Tag36h11HasWhiteOuterAndBlackQuadRing) {
  auto img = RenderTagImage("tag36h11", 0);
  ASSERT_TRUE(img.ok());
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(img->at<unsigned char>(0, i), 255);
    EXPECT_EQ(img->at<unsigned char>(9, i), 255);
    EXPECT_EQ(img->at<unsigned char>(i, 0), 255);
    EXPECT_EQ(img->at<unsigned char>(i, 9), 255);
  }
  for (int i = 1; i < 9; ++i) {
    EXPECT_EQ(img->at<unsigned char>(1, i), 0);
    EXPECT_EQ(img->at<unsigned char>(8, i), 0);
    EXPECT_EQ(img->at<unsigned char>(i, 1), 0);
    EXPECT_EQ(img->at<unsigned char>(i, 8), 0);
  }
}

TEST(TagImageTest, BadInput) {
  EXPECT_EQ(RenderTagImage("tagNope", 0).error().code, ErrorCode::kNotFound);
  auto r = RenderTagImage("tag36h11", 587);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.error().message.find("0..586"), std::string::npos) << r.error().message;
  EXPECT_FALSE(RenderTagImage("tag36h11", -1).ok());
}

}  // namespace
}  // namespace plantshadow

namespace plantshadow {
namespace {

// plant/ cannot see libapriltag; its list of families must be the library's.
TEST(TagFamilies, PlantFileFamiliesExistWithTheirCodeCounts) {
  for (const std::string& name : PlantFileTagFamilies()) {
    auto layout = GetTagFamilyLayout(name);
    ASSERT_TRUE(layout.ok()) << name;
    EXPECT_EQ(TagFamilyCodeCount(name).value_or(-1), layout->num_codes) << name;
    const MarkerSpec outer{name, 1.0, TagSizeEdge::kOuter};
    EXPECT_DOUBLE_EQ(outer.QuadEdge(), static_cast<double>(layout->width_at_border) / layout->total_width) << name;
  }
}

}  // namespace
}  // namespace plantshadow
