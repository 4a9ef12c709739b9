#include "plantshadow/survey/mark_height.h"

#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/survey/solve.h"
#include "plantshadow/testing/solve_test_util.h"

namespace plantshadow {
namespace {

using solve_test::FaceUpCorners;
using solve_test::MakeSolveScene;
using solve_test::RenderTag;
using ::testing::HasSubstr;

LandmarkRange Lm(const std::string& id, double k, double rel) {
  LandmarkRange l;
  l.id = id;
  l.true_range = 8.0;
  l.quad.range.range = 8.0 * k;
  l.quad.range.relative_sigma = rel;
  l.quad.edge_px = 100.0;
  l.quad.pixel_sigma = 0.1;
  return l;
}

TEST(MarkHeight, PrintScaleFromLandmarksRejectsAnOutlierAndSaysWhenItHasNone) {
  const double k = 1.0 / 1.005;
  const auto cal = CalibratePrintScale({Lm("L1", k, 1e-3), Lm("L2", k, 1e-3), Lm("L3", k, 2e-3), Lm("L4", 1.05 * k, 1e-3)},
                                       0.0005);
  EXPECT_EQ(cal.landmarks, 3);
  EXPECT_NEAR(cal.factor, k, 1e-12);
  EXPECT_NEAR(cal.sigma, 1.0 / std::sqrt(2.0 / (1e-6 + 0.25e-6) + 1.0 / (4e-6 + 0.25e-6)), 1e-12);
  ASSERT_EQ(cal.messages.size(), 1u);
  EXPECT_THAT(cal.messages[0], HasSubstr("landmark L4"));
  const auto none = CalibratePrintScale({}, 0.0005);
  EXPECT_EQ(none.factor, 1.0);
  EXPECT_EQ(none.sigma, 0.005);
  EXPECT_EQ(none.landmarks, 0);
  EXPECT_THAT(none.messages.at(0), HasSubstr("assumed 1 ± 0.5 %"));
}

TEST(MarkHeight, HeightCheckAndItsWords) {
  const HeightCheck c = CheckHeight(0.098, 0.008, 0.0, 0.0042);
  EXPECT_NEAR(c.difference, 0.098, 1e-15);
  EXPECT_NEAR(c.sigma, std::hypot(0.008, 0.0042), 1e-15);
  EXPECT_TRUE(c.off_plan);
  EXPECT_EQ(HeightMessage("PR1", c), "PR1 stands 98 ± 9 mm higher than planned");
  EXPECT_FALSE(CheckHeight(0.02, 0.005, 0.0, 0.005).off_plan);  // 2.8 σ
  EXPECT_EQ(HeightMessage("T", CheckHeight(-0.05, 0.003, 0.0, 0.0)), "T stands 50 ± 3 mm lower than planned");
}

// The solve scene with F2 on a 100 mm plinth the plan does not know of and every tag printed 0.5 % large.
solve_test::SolveScene PlinthScene() {
  solve_test::SolveScene s = MakeSolveScene();
  s.observations.tags.clear();
  const double quad = s.plant.markers.QuadEdge() * 1.005;
  for (size_t i = 0; i < s.plant.landmarks.size(); ++i) {
    const Eigen::Vector3d& x = s.landmark_truth[i];
    s.observations.tags.push_back(RenderTag(s.plant_from_camera, s.plant.landmarks[i].tag_id, x, FaceUpCorners(x, 0.0, quad), x));
  }
  s.facility_truth[1].position.z() = 0.1;
  for (size_t k = 0; k < s.plant.facilities.size(); ++k) {
    const PlanarPose marker = s.facility_truth[k] * s.plant.facilities[k].facility_from_marker;
    s.observations.tags.push_back(RenderTag(s.plant_from_camera, s.plant.facilities[k].tag_id, marker.position,
                                            FaceUpCorners(marker.position, marker.yaw, quad), marker.position));
  }
  return s;
}

TEST(MarkHeight, APlinthIsMeasuredFlaggedAndPlacedByItsRange) {
  const solve_test::SolveScene s = PlinthScene();
  auto measured = SolveShadow(s.plant, s.observations);
  ASSERT_TRUE(measured.ok()) << measured.error().ToString();
  SolveOptions assumed_options;
  assumed_options.height = HeightMode::kAssumed;
  auto assumed = SolveShadow(s.plant, s.observations, assumed_options);
  ASSERT_TRUE(assumed.ok());
  for (size_t k = 0; k < 3; ++k) {
    const FacilityResult& f = measured->shadow.facilities[k];
    ASSERT_TRUE(f.height.has_value()) << f.id;
    const double err = (f.plant_from_facility.position.head<2>() - s.facility_truth[k].position.head<2>()).norm();
    EXPECT_LT(err, 0.001) << f.id;  // noise-free data: the print scale cancels, the plinth is measured
    EXPECT_NEAR(f.height->measured_base, s.facility_truth[k].position.z(), 0.001) << f.id;
    EXPECT_EQ(f.height->off_plan, k == 1) << f.id;
    EXPECT_GT(f.height->sigma, 0.0);
    EXPECT_NEAR(f.height->planned_sigma, std::hypot(0.0075, 0.002), 1e-12);  // row 3 unsurveyed, 2 mm mounting
    EXPECT_FALSE(assumed->shadow.facilities[k].height.has_value());
  }
  const double assumed_err = (assumed->shadow.facilities[1].plant_from_facility.position.head<2>() -
                              s.facility_truth[1].position.head<2>()).norm();
  EXPECT_GT(assumed_err, 0.05);  // 100 mm of height at ~50 deg off the nadir
  EXPECT_THAT(::testing::PrintToString(measured->messages), HasSubstr("F2 stands 100 ± "));
  EXPECT_THAT(::testing::PrintToString(measured->messages), HasSubstr("mm higher than planned"));
}

TEST(MarkHeight, AQuadThatIsNotSquareFallsBackToThePlanAndSaysSo) {
  solve_test::SolveScene s = MakeSolveScene();
  for (TagObservation& t : s.observations.tags)
    if (t.tag_id == 12) t.corners[2] += Eigen::Vector2d(6.0, -4.0);  // a corner off
  auto r = SolveShadow(s.plant, s.observations);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_FALSE(r->shadow.facilities[2].height.has_value());
  EXPECT_TRUE(r->shadow.facilities[0].height.has_value());
  EXPECT_THAT(::testing::PrintToString(r->messages), HasSubstr("facility F3: the quad of tag 12 is not square"));
}

// The range σ of TagRangeOf against a Monte Carlo of its own error model: each
// edge line moved by its offset and angle noise (σ ∝ 1/sqrt(L) and L^-1.5, the
// ends of a mean-length edge at pixel_sigma), the corners intersected again.
// σ is never below the corner model's pixel_sigma / (f s) (seen face-on the
// edge lines give less); 75 deg off the nadir the edge lines give more, and the
// draws agree with it within 10 %.
TEST(MarkHeight, RangeSigmaFollowsTheEdgeLinesOfAnObliqueQuad) {
  const solve_test::SolveScene s = MakeSolveScene();
  Observations o = s.observations;
  o.tags.clear();
  o.pixel_sigma = 0.1;
  const Eigen::Vector3d c = s.plant_from_camera.translation;
  const double quad = s.plant.markers.QuadEdge();
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (const auto& [off_nadir_deg, yaw] : {std::pair{5.0, 0.3}, std::pair{75.0, 0.3}, std::pair{75.0, 0.785}}) {
    SCOPED_TRACE(std::to_string(off_nadir_deg) + " deg off the nadir, yaw " + std::to_string(yaw));
    const double d = c.z() * std::tan(DegToRad(off_nadir_deg));
    const Eigen::Vector3d x(c.x() + d * std::cos(0.4), c.y() + d * std::sin(0.4), 0.0);
    const double range = (x - c).norm();
    // About 60 px of quad at every range.
    const Intrinsics k = Intrinsics::CentredPinhole(60.0 * range / quad);
    const TagObservation t = RenderTag(s.plant_from_camera, 7, x, FaceUpCorners(x, yaw, quad), x, k);
    const Eigen::Matrix3d r_pc = s.plant_from_camera.RotationMatrix();
    auto q = TagRangeOf(o, t, r_pc, Eigen::Vector3d::UnitZ(), quad, 0.1);
    ASSERT_TRUE(q.ok()) << q.error().ToString();
    EXPECT_NEAR(q->range.range, range, 1e-6 * range);
    double mean_edge = 0.0;
    std::array<double, 4> length;
    for (size_t i = 0; i < 4; ++i) mean_edge += (length[i] = (t.corners[(i + 1) % 4] - t.corners[i]).norm()) / 4.0;
    const double kk = 0.5 * 0.1 * std::sqrt(mean_edge);
    double sum = 0.0, sum2 = 0.0;
    const int draws = 2000;
    for (int n = 0; n < draws; ++n) {
      std::array<Eigen::Vector2d, 4> p, dir;
      for (size_t i = 0; i < 4; ++i) {
        const Eigen::Vector2d e = (t.corners[(i + 1) % 4] - t.corners[i]) / length[i];
        const Eigen::Vector2d normal(-e.y(), e.x());
        p[i] = 0.5 * (t.corners[i] + t.corners[(i + 1) % 4]) + kk / std::sqrt(length[i]) * n01(rng) * normal;
        dir[i] = Eigen::Rotation2Dd(kk * std::sqrt(12.0) / std::pow(length[i], 1.5) * n01(rng)) * e;
      }
      TagObservation moved = t;
      for (size_t j = 0; j < 4; ++j) {
        const size_t a = (j + 3) % 4;
        Eigen::Matrix2d m;
        m << dir[a], -dir[j];
        const Eigen::Vector2d st = m.colPivHouseholderQr().solve(p[j] - p[a]);
        moved.corners[j] = p[a] + st.x() * dir[a];
      }
      auto r = TagRangeOf(o, moved, r_pc, Eigen::Vector3d::UnitZ(), quad, 0.1);
      ASSERT_TRUE(r.ok());
      sum += r->range.range;
      sum2 += r->range.range * r->range.range;
    }
    const double mc_sigma = std::sqrt(sum2 / draws - (sum / draws) * (sum / draws));
    const double sigma = q->range.relative_sigma * q->range.range;
    const double corner_model = 0.1 / (k.fx * quad / range) * range;
    std::cout << off_nadir_deg << " deg off the nadir, yaw " << yaw << ": range " << range << " m, σ " << 1e3 * sigma
              << " mm, Monte Carlo " << 1e3 * mc_sigma << " mm, corner model " << 1e3 * corner_model << " mm\n";
    EXPECT_NEAR(sigma, std::max(mc_sigma, corner_model), 0.1 * sigma);
    if (off_nadir_deg < 10.0) {
      EXPECT_LT(mc_sigma, corner_model);
    } else {
      EXPECT_GT(sigma, 1.15 * corner_model);
    }
  }
}

}  // namespace
}  // namespace plantshadow
