#include "plantshadow/vision/camera_response.h"

#include <cmath>

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(CameraResponseTest, SrgbMatchesTheStandardsValues) {
  const CameraResponse srgb = CameraResponse::Srgb();
  // IEC 61966-2-1: 18 % grey encodes to about 0.4614; 0.5 to 0.7354; the linear toe.
  EXPECT_NEAR(srgb.Encode(0.18), 0.46135, 1e-4);
  EXPECT_NEAR(srgb.Encode(0.5), 0.73536, 1e-4);
  EXPECT_NEAR(srgb.Encode(0.002), 12.92 * 0.002, 1e-12);
  EXPECT_DOUBLE_EQ(srgb.Encode(0.0), 0.0);
  EXPECT_NEAR(srgb.Encode(1.0), 1.0, 1e-12);
  // Continuous at the break point (both pieces within 1e-4 there).
  EXPECT_NEAR(srgb.Encode(0.0031308 - 1e-9), srgb.Encode(0.0031308 + 1e-9), 1e-4);
}

TEST(CameraResponseTest, EveryKindRoundTrips) {
  CameraResponse table;
  table.kind = CameraResponse::Kind::kTable;
  for (int i = 0; i < 256; ++i) table.table.push_back(std::pow(i / 255.0, 2.0));
  ASSERT_TRUE(table.Check().ok());
  for (const CameraResponse& r : {CameraResponse::Linear(), CameraResponse::Srgb(), CameraResponse::Gamma(2.2), table}) {
    for (double l = 0.0; l <= 1.0; l += 0.01) {
      EXPECT_NEAR(r.Decode(r.Encode(l)), l, 2e-3) << r.Describe() << " at " << l;
    }
  }
  EXPECT_NEAR(CameraResponse::Gamma(2.2).Decode(0.5), std::pow(0.5, 2.2), 1e-12);
  // A table maps a code exactly to its entry.
  EXPECT_DOUBLE_EQ(table.Decode(100 / 255.0), std::pow(100 / 255.0, 2.0));
  // Values outside [0, 1] clamp.
  EXPECT_DOUBLE_EQ(CameraResponse::Srgb().Decode(1.5), 1.0);
  EXPECT_DOUBLE_EQ(CameraResponse::Srgb().Encode(-0.1), 0.0);
}

TEST(CameraResponseTest, DecodeTableIsMonotoneAndScaled) {
  const auto lut = CameraResponse::Srgb().DecodeTable255();
  EXPECT_FLOAT_EQ(lut[0], 0.0f);
  EXPECT_NEAR(lut[255], 255.0f, 1e-3);
  EXPECT_NEAR(lut[128], 255.0 * std::pow((128 / 255.0 + 0.055) / 1.055, 2.4), 1e-3);
  for (size_t i = 1; i < lut.size(); ++i) EXPECT_GT(lut[i], lut[i - 1]);
}

TEST(CameraResponseTest, ParsesNamesAndRefusesOthers) {
  EXPECT_EQ(ParseCameraResponse("srgb")->kind, CameraResponse::Kind::kSrgb);
  EXPECT_EQ(ParseCameraResponse("linear")->kind, CameraResponse::Kind::kLinear);
  auto g = ParseCameraResponse("gamma 1.8");
  ASSERT_TRUE(g.ok());
  EXPECT_DOUBLE_EQ(g->gamma, 1.8);
  EXPECT_EQ(g->Describe(), "gamma 1.8");
  for (const char* bad : {"", "sRGB", "gamma", "gamma x", "gamma 2.2 extra", "gamma 0", "gamma 9"}) {
    auto r = ParseCameraResponse(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().message.find("expected"), std::string::npos) << r.error().message;
  }
  CameraResponse short_table;
  short_table.kind = CameraResponse::Kind::kTable;
  short_table.table = {0.0, 1.0};
  EXPECT_FALSE(short_table.Check().ok());
  short_table.table.assign(256, 0.5);
  EXPECT_FALSE(short_table.Check().ok());  // flat
}

}  // namespace
}  // namespace plantshadow
