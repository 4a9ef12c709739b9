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
  EXPECT_NEAR(slew.SlewTime({0, 0}, {DegToRad(90), 0}), 1.1, 1e-12);
  // 3 deg: triangular, 2 sqrt(3/300) = 0.2 s.
  EXPECT_NEAR(slew.SlewTime({0, 0}, {0, DegToRad(-3)}), 0.2, 1e-12);
  // Pan goes the short way across +-180.
  EXPECT_NEAR(slew.SlewTime({DegToRad(179), 0}, {DegToRad(-179), 0}), 2.0 * std::sqrt(2.0 / 300.0), 1e-12);
}

TEST(PlanVisitOrder, VisitsEveryDirectionOnceAndBeatsAShuffledTour) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pan(-kPi, kPi), tilt(-kPi / 2, 0);
  std::vector<PanTilt> dirs(150);
  for (auto& d : dirs) d = {pan(rng), tilt(rng)};
  const SlewModel slew;
  const std::vector<int> order = PlanVisitOrder({0, -kPi / 2}, dirs, slew);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> all(dirs.size());
  std::iota(all.begin(), all.end(), 0);
  EXPECT_EQ(sorted, all);
  std::vector<int> shuffled = all;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const double planned = TourTime({0, -kPi / 2}, dirs, order, slew);
  EXPECT_LT(planned, 0.4 * TourTime({0, -kPi / 2}, dirs, shuffled, slew));
}

TEST(PlanVisitOrder, PointsOnALineAreVisitedInOrder) {
  std::vector<PanTilt> dirs;
  for (int i : {4, 0, 3, 1, 2}) dirs.push_back({DegToRad(10.0 * i), DegToRad(-45)});
  const std::vector<int> order = PlanVisitOrder({DegToRad(-10), DegToRad(-45)}, dirs, SlewModel{});
  EXPECT_EQ(order, (std::vector<int>{1, 3, 4, 2, 0}));
}

TEST(PlanVisitOrder, EmptyInput) { EXPECT_TRUE(PlanVisitOrder({0, 0}, {}, SlewModel{}).empty()); }

}  // namespace
}  // namespace plantshadow
