#include "plantshadow/core/clock.h"

#include <gtest/gtest.h>

#include <chrono>

namespace plantshadow {
namespace {

TEST(VirtualClock, AdvancesWithoutSleeping) {
  VirtualClock clock;
  const auto wall_start = std::chrono::steady_clock::now();
  clock.SleepFor(3600.0);
  EXPECT_DOUBLE_EQ(clock.Now(), 3600.0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(), 1.0);
  clock.AdvanceTo(10.0);  // never backwards
  EXPECT_DOUBLE_EQ(clock.Now(), 3600.0);
  clock.AdvanceTo(3601.5);
  EXPECT_DOUBLE_EQ(clock.Now(), 3601.5);
  EXPECT_TRUE(clock.IsVirtual());
}

TEST(WallClock, IsMonotonic) {
  WallClock clock;
  const double a = clock.Now();
  clock.SleepFor(0.01);
  EXPECT_GE(clock.Now() - a, 0.009);
  EXPECT_FALSE(clock.IsVirtual());
}

}  // namespace
}  // namespace plantshadow
