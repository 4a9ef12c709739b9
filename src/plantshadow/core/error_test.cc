#include "plantshadow/core/error.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

Result<int> ParsePositive(int v) {
  if (v <= 0) return MakeError(ErrorCode::kInvalidArgument, "value " + std::to_string(v) + " must be > 0");
  return v;
}

Status UsesParse(int v) {
  PS_RETURN_IF_ERROR(ParsePositive(v));
  return Status::Ok();
}

TEST(Result, HoldsValueOrError) {
  auto good = ParsePositive(3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
  auto bad = ParsePositive(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(bad.error().ToString(), "invalid argument: value -1 must be > 0");
}

TEST(Status, PropagatesErrors) {
  EXPECT_TRUE(UsesParse(1).ok());
  const Status s = UsesParse(0);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().WithContext("plant.yaml:3").message, "plant.yaml:3: value 0 must be > 0");
}

TEST(CheckDeathTest, AbortsWithLocation) {
  EXPECT_DEATH(PS_CHECK(1 + 1 == 3, "arithmetic"), "check failed at .*error_test.cc.*arithmetic");
}

}  // namespace
}  // namespace plantshadow
