#include "plantshadow/survey/report.h"

#include <cmath>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

FacilityResult Found(const std::string& id, double x, double y, double yaw, double sigma_x, double sigma_y,
                     double sigma_yaw) {
  FacilityResult f;
  f.id = id;
  f.found = true;
  f.plant_from_facility = {{x, y, 0.0}, yaw};
  f.covariance.diagonal() << sigma_x * sigma_x, sigma_y * sigma_y, sigma_yaw * sigma_yaw;
  return f;
}

TEST(CompareWithTruth, ErrorsAndHowWellSigmaCoversThem) {
  Shadow shadow;
  // F1: 3-4-5 mm off, σ_xy = 5 mm: (error/σ)² = 1. F2: 30 mm off, σ_xy = 10 mm: 9, beyond 2σ.
  shadow.facilities.push_back(Found("F1", 1.003, 2.004, DegToRad(10.1), 0.003, 0.004, DegToRad(0.1)));
  shadow.facilities.push_back(Found("F2", 5.030, 6.000, DegToRad(-20.0), 0.006, 0.008, DegToRad(0.5)));
  FacilityResult missing;
  missing.id = "F3";
  shadow.facilities.push_back(missing);  // not found: not compared
  SimulationSpec truth;
  truth.plant_from_facility["F1"] = {{1.0, 2.0, 0.0}, DegToRad(10.0)};
  truth.plant_from_facility["F2"] = {{5.0, 6.0, 0.0}, DegToRad(-20.0)};
  truth.plant_from_facility["F3"] = {{9.0, 9.0, 0.0}, 0.0};

  const auto acc = CompareWithTruth(shadow, truth);
  ASSERT_TRUE(acc.has_value());
  ASSERT_EQ(acc->facilities.size(), 2u);
  EXPECT_NEAR(acc->max_xy_error, 0.030, 1e-9);
  EXPECT_NEAR(acc->rms_xy_error, std::sqrt((0.005 * 0.005 + 0.030 * 0.030) / 2.0), 1e-9);
  EXPECT_NEAR(acc->max_abs_yaw_error, DegToRad(0.1), 1e-9);
  EXPECT_NEAR(acc->mean_predicted_sigma_xy, (0.005 + 0.010) / 2.0, 1e-9);
  EXPECT_NEAR(acc->mean_normalised_xy_error2, (1.0 + 9.0) / 2.0, 1e-6);
  EXPECT_NEAR(acc->mean_normalised_yaw_error2, (1.0 + 0.0) / 2.0, 1e-6);
  EXPECT_EQ(acc->beyond_2_sigma_xy, 1);
}

TEST(CompareWithTruth, NothingToCompareWithoutATruthOrAFoundFacility) {
  Shadow shadow;
  shadow.facilities.push_back(Found("F1", 1.0, 2.0, 0.0, 0.001, 0.001, 0.001));
  EXPECT_FALSE(CompareWithTruth(shadow, std::nullopt).has_value());
  SimulationSpec other;
  other.plant_from_facility["F9"] = {{0.0, 0.0, 0.0}, 0.0};
  EXPECT_FALSE(CompareWithTruth(shadow, other).has_value());
}

TEST(CompareWithTruth, AZeroSigmaIsLeftOutOfTheNormalisedErrorNotDividedBy) {
  Shadow shadow;
  shadow.facilities.push_back(Found("F1", 1.01, 2.0, 0.0, 0.0, 0.0, 0.0));
  SimulationSpec truth;
  truth.plant_from_facility["F1"] = {{1.0, 2.0, 0.0}, 0.0};
  const auto acc = CompareWithTruth(shadow, truth);
  ASSERT_TRUE(acc.has_value());
  EXPECT_NEAR(acc->max_xy_error, 0.01, 1e-9);
  EXPECT_EQ(acc->mean_normalised_xy_error2, 0.0);
  EXPECT_EQ(acc->beyond_2_sigma_xy, 0);
  EXPECT_TRUE(std::isfinite(acc->mean_normalised_yaw_error2));
}

}  // namespace
}  // namespace plantshadow
