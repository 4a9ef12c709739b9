#include "plantshadow/flow/flow_render.h"

#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "plantshadow/testing/flow_test_util.h"

namespace plantshadow {
namespace {

// CIE 1976 L*a*b* of an sRGB colour (D65), for colour distances people see.
Eigen::Vector3d SrgbToLab(double r, double g, double b) {
  const auto lin = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
  const double R = lin(r), G = lin(g), B = lin(b);
  const double X = (0.4124 * R + 0.3576 * G + 0.1805 * B) / 0.95047, Y = 0.2126 * R + 0.7152 * G + 0.0722 * B,
               Z = (0.0193 * R + 0.1192 * G + 0.9505 * B) / 1.08883;
  const auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
  return {116.0 * f(Y) - 16.0, 500.0 * (f(X) - f(Y)), 200.0 * (f(Y) - f(Z))};
}

TEST(FlowRender, FortyProductStylesAreToldApart) {
  std::set<std::pair<size_t, int>> seen;
  for (size_t i = 0; i < 40; ++i) {
    const ProductStyle a = ProductStyleOf(i);
    for (size_t j = i + 1; j < 40; ++j) {
      const ProductStyle b = ProductStyleOf(j);
      if (a.dash != b.dash) continue;
      // Same dash: the colours differ by a Delta E*ab well above "look alike" (~10).
      EXPECT_GT((SrgbToLab(a.r, a.g, a.b) - SrgbToLab(b.r, b.g, b.b)).norm(), 20.0) << i << " vs " << j;
    }
    EXPECT_TRUE(seen.insert({i % 10, a.dash}).second);
  }
}

TEST(FlowRender, LabelsOfNeighbouringFacilitiesDoNotOverlap) {
  // Three small tables side by side whose names are wider than the tables.
  std::vector<LabelRequest> req;
  for (int i = 0; i < 3; ++i) {
    LabelRequest r;
    r.x = 200.0 + 30.0 * i;
    r.y = 200.0;
    r.w = 120.0;
    r.h = 16.0;
    r.ax0 = r.x - 12.0;
    r.ax1 = r.x + 12.0;
    r.ay0 = 180.0;
    r.ay1 = 220.0;
    req.push_back(r);
  }
  const std::vector<LabelPlace> p = PlaceLabels(req, 800.0, 600.0);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_FALSE(p[0].moved);  // the first keeps its place on the facility
  EXPECT_TRUE(p[1].moved);
  EXPECT_TRUE(p[2].moved);
  for (size_t i = 0; i < 3; ++i) {
    for (size_t j = i + 1; j < 3; ++j) {
      const bool apart = p[i].x + req[i].w <= p[j].x || p[j].x + req[j].w <= p[i].x || p[i].y + req[i].h <= p[j].y ||
                         p[j].y + req[j].h <= p[i].y;
      EXPECT_TRUE(apart) << i << " overlaps " << j;
    }
  }
}

TEST(FlowRender, HeatmapTicksAreDecadesDownToTheDrawnThreshold) {
  // v(d) = log(1 + 1000 d / d_max) / log(1001) >= 0.05 down to d = 1 s for d_max = 1000 s.
  const std::vector<double> t = HeatmapTicks(1000.0);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_DOUBLE_EQ(t[0], 1000.0);
  EXPECT_NEAR(t[3], 1.0, 1e-9);
  EXPECT_TRUE(HeatmapTicks(0.0).empty());
}

TEST(FlowRender, SpaghettiOfALongNoisyStandStillIsDecimated) {
  const FlowLayout layout =
      BuildFlowLayoutFromPoses(flow_testing::MakeFlowPlant(), flow_testing::FlowPlantPoses(), 0.3).value();
  RtlsTrace trace;
  trace.tracks.push_back({"T1", {}});
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.2);
  for (int i = 0; i < 200000; ++i) trace.tracks[0].samples.push_back({1765540800.0 + 0.5 * i, 5.0 + n(rng), 4.0 + n(rng)});
  FlowRenderOptions o;
  o.max_path_vertices = 5000;
  const std::string svg = RenderSpaghettiSvg(layout, trace, o).value();
  // 200 000 noisy samples drawn one by one take ~4 MB; decimated to <= 5000 vertices, well under 1 MB.
  EXPECT_LT(svg.size(), 600000u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow
