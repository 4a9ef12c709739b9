#include "plantshadow/flow/rtls_transform.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

using ::testing::HasSubstr;

std::vector<FitPoint> MakePoints(const Similarity2d& plant_from_rtls, int n, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::normal_distribution<double> e(0.0, 1.0);
  std::vector<FitPoint> pts;
  for (int i = 0; i < n; ++i) {
    FitPoint p;
    p.name = "K" + std::to_string(i);
    p.in_rtls = {u(rng), u(rng)};
    p.in_plant = plant_from_rtls * p.in_rtls + noise * Eigen::Vector2d(e(rng), e(rng));
    pts.push_back(p);
  }
  return pts;
}

TEST(RtlsTransform, InverseAndComposition) {
  const Similarity2d t{{3.0, -2.0}, DegToRad(37.0), 1.25};
  const Eigen::Vector2d x(1.5, -4.0);
  EXPECT_TRUE((Inverse(t) * (t * x)).isApprox(x, 1e-12));
  // A quarter turn about the origin, then shift: (1, 0) -> (0, 1) -> (3, -1) with scale 1.
  const Similarity2d q{{3.0, -2.0}, DegToRad(90.0), 1.0};
  EXPECT_TRUE((q * Eigen::Vector2d(1.0, 0.0)).isApprox(Eigen::Vector2d(3.0, -1.0), 1e-12));
}

TEST(RtlsTransform, MinimalTwoPointsExact) {
  const Similarity2d truth{{12.0, 4.0}, DegToRad(-120.0), 1.0};
  const Result<TransformFit> fit = FitPlantFromRtls(MakePoints(truth, 2, 0.0, 1), false);
  ASSERT_TRUE(fit.ok()) << fit.error().ToString();
  EXPECT_NEAR(fit->plant_from_rtls.yaw, truth.yaw, 1e-12);
  EXPECT_TRUE(fit->plant_from_rtls.translation.isApprox(truth.translation, 1e-10));
  EXPECT_LT(fit->rms_residual, 1e-10);
}

TEST(RtlsTransform, OverdeterminedSimilarityWithNoise) {
  const Similarity2d truth{{-5.0, 8.0}, DegToRad(33.0), 1.02};
  const Result<TransformFit> fit = FitPlantFromRtls(MakePoints(truth, 12, 0.02, 7), true);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->plant_from_rtls.yaw, truth.yaw, DegToRad(0.3));
  EXPECT_NEAR(fit->plant_from_rtls.scale, truth.scale, 3e-3);
  EXPECT_LT((fit->plant_from_rtls.translation - truth.translation).norm(), 0.03);
  EXPECT_NEAR(fit->rms_residual, 0.02 * std::sqrt(2.0), 0.015);
  EXPECT_GE(fit->max_residual, fit->rms_residual);
  EXPECT_EQ(fit->points, 12);
  // A rigid fit of scaled data leaves the scale error in the residual.
  const Result<TransformFit> rigid = FitPlantFromRtls(MakePoints(truth, 12, 0.0, 7), false);
  ASSERT_TRUE(rigid.ok());
  EXPECT_DOUBLE_EQ(rigid->plant_from_rtls.scale, 1.0);
  EXPECT_GT(rigid->rms_residual, 0.05);
}

TEST(RtlsTransform, DegenerateInputFailsCleanly) {
  EXPECT_EQ(FitPlantFromRtls({}, false).error().code, ErrorCode::kDegenerate);
  const Result<TransformFit> one = FitPlantFromRtls({{"a", {0, 0}, {1, 1}}}, false);
  ASSERT_FALSE(one.ok());
  EXPECT_THAT(one.error().message, HasSubstr("at least 2 known points, got 1"));
  const Result<TransformFit> same = FitPlantFromRtls({{"a", {1, 1}, {1, 1}}, {"b", {1, 1}, {3, 1}}}, false);
  ASSERT_FALSE(same.ok());
  EXPECT_THAT(same.error().message, HasSubstr("RTLS positions"));
  const Result<TransformFit> plant_same = FitPlantFromRtls({{"a", {0, 0}, {1, 1}}, {"b", {2, 0}, {1, 1}}}, false);
  ASSERT_FALSE(plant_same.ok());
  EXPECT_EQ(plant_same.error().code, ErrorCode::kDegenerate);
}

TEST(RtlsTransform, SpecAndFitPointFiles) {
  const Result<Similarity2d> t = ParseTransformSpec("1.5, -2, 90");
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(t->yaw, DegToRad(90.0), 1e-15);
  EXPECT_DOUBLE_EQ(t->scale, 1.0);
  EXPECT_DOUBLE_EQ(ParseTransformSpec("0,0,0,0.5")->scale, 0.5);
  EXPECT_THAT(ParseTransformSpec("1,2").error().message, HasSubstr("x,y,yaw_deg[,scale]"));
  EXPECT_THAT(ParseTransformSpec("1,2,east").error().message, HasSubstr("yaw_deg"));
  EXPECT_FALSE(ParseTransformSpec("1,2,3,-1").ok());

  const Result<std::vector<FitPoint>> pts =
      ParseFitPointsCsv("# known points\nname,rtls_x,rtls_y,plant_x,plant_y\nL1,0,0,10,5\nL2,1,0,10,6\n", "k.csv");
  ASSERT_TRUE(pts.ok()) << pts.error().ToString();
  ASSERT_EQ(pts->size(), 2u);
  EXPECT_EQ((*pts)[1].name, "L2");
  EXPECT_DOUBLE_EQ((*pts)[1].in_plant.y(), 6.0);
  const Result<TransformFit> fit = FitPlantFromRtls(*pts, false);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->plant_from_rtls.yaw, DegToRad(90.0), 1e-12);
  const Result<std::vector<FitPoint>> bad = ParseFitPointsCsv("name,rtls_x,rtls_y,plant_x,plant_y\nL1,0,0,ten,5\n", "k.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.error().message, HasSubstr("k.csv:2: plant_x: expected a finite number in metres, got 'ten'"));
  EXPECT_THAT(ParseFitPointsCsv("name,x,y\n", "k.csv").error().message, HasSubstr("missing column 'rtls_x'"));
}

TEST(RtlsTransform, TransformTraceMapsEverySample) {
  RtlsTrace trace;
  trace.tracks.push_back({"A", {{0.0, 1.0, 0.0}, {1.0, 0.0, 2.0}}});
  TransformTrace({{10.0, 0.0}, DegToRad(90.0), 2.0}, &trace);
  EXPECT_NEAR(trace.tracks[0].samples[0].x, 10.0, 1e-12);
  EXPECT_NEAR(trace.tracks[0].samples[0].y, 2.0, 1e-12);
  EXPECT_NEAR(trace.tracks[0].samples[1].x, 6.0, 1e-12);
  EXPECT_NEAR(trace.tracks[0].samples[1].y, 0.0, 1e-12);
}

}  // namespace
}  // namespace plantshadow
