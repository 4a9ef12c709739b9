#include "plantshadow/scan/visit_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

TEST(SlewModel, TrapezoidalTimes) {
  const SlewModel slew;  // 150 deg/s, 300 deg/s^2
  // 90 deg: cruising, 90/150 + 150/300 = 1.1 s.
  EXPECT_NEAR(slew.SlewTime(PanTilt{0, 0}, PanTilt{DegToRad(90), 0}), 1.1, 1e-12);
  // 3 deg: triangular, 2 sqrt(3/300) = 0.2 s.
  EXPECT_NEAR(slew.SlewTime(PanTilt{0, 0}, PanTilt{0, DegToRad(-3)}), 0.2, 1e-12);
  // Pan goes the short way across +-180.
  EXPECT_NEAR(slew.SlewTime(PanTilt{DegToRad(179), 0}, PanTilt{DegToRad(-179), 0}), 2.0 * std::sqrt(2.0 / 300.0), 1e-12);
}

TEST(PlanVisitOrder, VisitsEveryDirectionOnceAndBeatsAShuffledTour) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pan(-kPi, kPi), tilt(-kPi / 2, 0);
  std::vector<CameraTarget> dirs(150);
  for (auto& d : dirs) d = {{pan(rng), tilt(rng)}, 1.0};
  const SlewModel slew;
  const std::vector<int> order = PlanVisitOrder({{0, -kPi / 2}, 1.0}, dirs, slew);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> all(dirs.size());
  std::iota(all.begin(), all.end(), 0);
  EXPECT_EQ(sorted, all);
  std::vector<int> shuffled = all;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const double planned = TourTime({{0, -kPi / 2}, 1.0}, dirs, order, slew);
  EXPECT_LT(planned, 0.4 * TourTime({{0, -kPi / 2}, 1.0}, dirs, shuffled, slew));
}

TEST(PlanVisitOrder, PointsOnALineAreVisitedInOrder) {
  std::vector<CameraTarget> dirs;
  for (int i : {4, 0, 3, 1, 2}) dirs.push_back({{DegToRad(10.0 * i), DegToRad(-45)}, 1.0});
  const std::vector<int> order = PlanVisitOrder({{DegToRad(-10), DegToRad(-45)}, 1.0}, dirs, SlewModel{});
  EXPECT_EQ(order, (std::vector<int>{1, 3, 4, 2, 0}));
}

TEST(PlanVisitOrder, ZoomTravelCounts) {
  // Two views at the same angle but far apart in zoom cost the zoom's travel.
  const SlewModel slew;
  EXPECT_NEAR(slew.SlewTime(CameraTarget{{0, -1}, 1.0}, CameraTarget{{0, -1}, 9999.0}), 2.5, 1e-12);
  // Visiting the near-zoom view first, then the other, beats going back and forth.
  const std::vector<CameraTarget> dirs = {{{0.01, -1}, 9000}, {{0.02, -1}, 1000}, {{0.03, -1}, 9000}};
  const std::vector<int> order = PlanVisitOrder({{0, -1}, 1000}, dirs, slew);
  EXPECT_EQ(order.front(), 1);
}

TEST(PlanVisitOrder, EmptyInput) { EXPECT_TRUE(PlanVisitOrder({{0, 0}, 1.0}, {}, SlewModel{}).empty()); }

}  // namespace
}  // namespace plantshadow
