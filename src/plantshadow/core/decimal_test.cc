#include "plantshadow/core/decimal.h"

#include <cstdlib>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(ShortestDecimal, WritesPlainLengthsWithoutTrailingDigits) {
  EXPECT_EQ(ShortestDecimal(2.5), "2.5");
  EXPECT_EQ(ShortestDecimal(0.1), "0.1");
  EXPECT_EQ(ShortestDecimal(-12.0), "-12");
  EXPECT_EQ(ShortestDecimal(0.0), "0");
  EXPECT_EQ(ShortestDecimal(10.502), "10.502");
  EXPECT_EQ(ShortestDecimal(0.25), "0.25");
  EXPECT_EQ(ShortestDecimal(0.00001), "1e-05");  // shorter than 0.00001
}

TEST(ShortestDecimal, ReadsBackToTheSameDouble) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> length(-100.0, 100.0);
  for (int i = 0; i < 10000; ++i) {
    const double v = length(rng);
    const std::string text = ShortestDecimal(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(std::strtod(ShortestDecimal(tiny).c_str(), nullptr), tiny);
  const double huge = std::numeric_limits<double>::max();
  EXPECT_EQ(std::strtod(ShortestDecimal(huge).c_str(), nullptr), huge);
}

}  // namespace
}  // namespace plantshadow
