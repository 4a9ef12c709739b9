#include "plantshadow/geometry/axis_correction.h"

#include <random>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

TEST(AxisCorrection, PaperEq23AtKnownAngles) {
  AxisCorrection c = AxisCorrection::Paper();
  c.tilt_axis_offset = 0.0;  // Eq. 23 alone
  ASSERT_TRUE(c.Check().ok());
  // theta_real = theta_set + 0.0132 theta_set + 1.241 (degrees).
  EXPECT_NEAR(RadToDeg(c.TrueFromReported({0.0, DegToRad(-90.0)}).tilt), -90.0 - 1.188 + 1.241, 1e-12);
  EXPECT_NEAR(RadToDeg(c.TrueFromReported({0.0, DegToRad(-45.0)}).tilt), -45.0 - 0.594 + 1.241, 1e-12);
  EXPECT_NEAR(RadToDeg(c.TrueFromReported({0.0, 0.0}).tilt), 1.241, 1e-12);
  EXPECT_NEAR(c.TrueFromReported({0.7, -0.3}).pan, 0.7, 1e-15);
}

TEST(AxisCorrection, TiltAxisOffsetMovesTheNadirSideways) {
  AxisCorrection c;
  c.tilt_axis_offset = DegToRad(0.06);
  // At reported tilt -90 the optical axis is 0.06 deg from the pan axis (+z of C),
  // toward image right, i.e. toward pan + 90 deg.
  const double pan = DegToRad(30.0);
  const Eigen::Vector3d d = BearingFromPanTilt(c.TrueFromReported({pan, DegToRad(-90.0)}));
  EXPECT_NEAR(std::acos(d.z()), DegToRad(0.06), 1e-12);
  const Eigen::Vector3d sideways = RotZ(pan) * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(d.dot(sideways), std::sin(DegToRad(0.06)), 1e-14);
  // It equals the view frame's optical axis turned by c about the image y axis.
  for (double tilt_deg : {-80.0, -45.0, -5.0}) {
    const PanTilt pt{0.4, DegToRad(tilt_deg)};
    const Eigen::Vector3d expected =
        CameraFromViewRotation(pt) * Eigen::Vector3d(std::sin(c.tilt_axis_offset), 0.0, std::cos(c.tilt_axis_offset));
    EXPECT_LT((BearingFromPanTilt(c.TrueFromReported(pt)) - expected).norm(), 1e-14) << tilt_deg;
  }
  EXPECT_FALSE(c.Reachable({0.0, -kPi / 2}));
  EXPECT_TRUE(c.Reachable({0.0, DegToRad(-89.9)}));
}

TEST(AxisCorrection, RoundTripBothDirections) {
  AxisCorrection c = AxisCorrection::Paper();
  c.pan_offset = DegToRad(-0.37);
  c.tilt_offset = DegToRad(0.02);
  ASSERT_TRUE(c.Check().ok());
  for (double pan_deg = -350; pan_deg <= 350; pan_deg += 35) {
    for (double tilt_deg = -90; tilt_deg <= 0; tilt_deg += 2.5) {
      const PanTilt reported{DegToRad(pan_deg), DegToRad(tilt_deg)};
      const PanTilt back = c.ReportedFromTrue(c.TrueFromReported(reported));
      EXPECT_NEAR(back.pan, reported.pan, 1e-12) << pan_deg << " " << tilt_deg;
      EXPECT_NEAR(back.tilt, reported.tilt, 1e-12) << pan_deg << " " << tilt_deg;
      // And the other way for reachable true angles.
      const PanTilt truth{DegToRad(pan_deg), DegToRad(std::max(tilt_deg, -89.8))};
      ASSERT_TRUE(c.Reachable(truth));
      const PanTilt again = c.TrueFromReported(c.ReportedFromTrue(truth));
      EXPECT_LT((BearingFromPanTilt(again) - BearingFromPanTilt(truth)).norm(), 1e-12);
    }
  }
}

TEST(AxisCorrection, CheckRejectsImplausibleTerms) {
  AxisCorrection c;
  EXPECT_TRUE(c.Check().ok());
  c.tilt_slope = 0.7;
  EXPECT_FALSE(c.Check().ok());
  c = AxisCorrection();
  c.pan_offset = std::nan("");
  EXPECT_EQ(c.Check().error().code, ErrorCode::kInvalidArgument);
  c = AxisCorrection();
  c.tilt_axis_offset = DegToRad(20.0);
  EXPECT_FALSE(c.Check().ok());
}

TEST(FitTiltCorrection, RecoversModelExactlyWithoutNoise) {
  const double a = 0.0132;
  const double b = DegToRad(1.241);
  std::vector<std::pair<double, double>> pairs;
  for (double deg = -90; deg <= 0; deg += 5) {
    const double set = DegToRad(deg);
    pairs.emplace_back(set, set + a * set + b);
  }
  const Result<AxisCorrectionFit> fit = FitTiltCorrection(pairs);
  ASSERT_TRUE(fit.ok()) << fit.error().ToString();
  EXPECT_NEAR(fit->tilt_slope, a, 1e-13);
  EXPECT_NEAR(fit->tilt_bias, b, 1e-13);
  EXPECT_LT(fit->residual_rms, 1e-14);
  EXPECT_EQ(fit->num_pairs, 19);
}

TEST(FitTiltCorrection, WithNoiseWithinItsStandardError) {
  // The paper's protocol: -90..0 deg in 5 deg steps, 50 repetitions each,
  // reference noise sigma 0.01 deg. Standard errors of the line fit are
  // 1.2e-5 for a and 6.2e-4 deg for b (intercept at set = 0); allow 5 sigma.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, DegToRad(0.01));
  const double a = 0.0132;
  const double b = DegToRad(1.241);
  std::vector<std::pair<double, double>> pairs;
  for (double deg = -90; deg <= 0; deg += 5) {
    for (int k = 0; k < 50; ++k) {
      const double set = DegToRad(deg);
      pairs.emplace_back(set, set + a * set + b + noise(rng));
    }
  }
  const Result<AxisCorrectionFit> fit = FitTiltCorrection(pairs);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->tilt_slope, a, 6e-5);
  EXPECT_NEAR(RadToDeg(fit->tilt_bias), 1.241, 3.1e-3);
  EXPECT_NEAR(RadToDeg(fit->residual_rms), 0.01, 0.001);
}

TEST(FitTiltCorrection, DegenerateInputIsATypedError) {
  EXPECT_EQ(FitTiltCorrection({{0.1, 0.2}}).error().code, ErrorCode::kDegenerate);
  EXPECT_EQ(FitTiltCorrection({{-0.5, -0.4}, {-0.5, -0.41}, {-0.5, -0.39}}).error().code, ErrorCode::kDegenerate);
  const auto nan = FitTiltCorrection({{-0.5, -0.4}, {-0.2, std::nan("")}});
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().message.find("pair 1"), std::string::npos) << nan.error().message;
}

TEST(FitPanOffset, RecoversOffsetAcrossTheSeam) {
  const double offset = DegToRad(0.37);
  std::vector<std::pair<double, double>> pairs;
  for (double deg = 45; deg <= 315; deg += 45) {
    const double set = DegToRad(deg);
    pairs.emplace_back(set, WrapAngle(set + offset));  // reference reported in (-pi, pi]
  }
  const Result<PanOffsetFit> fit = FitPanOffset(pairs);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->pan_offset, offset, 1e-13);
  EXPECT_LT(fit->residual_rms, 1e-13);

  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, DegToRad(0.02));
  pairs.clear();
  for (int k = 0; k < 400; ++k) {
    const double set = DegToRad(-179.0 + 0.9 * k);
    pairs.emplace_back(set, set - offset + noise(rng));
  }
  const Result<PanOffsetFit> noisy = FitPanOffset(pairs);
  ASSERT_TRUE(noisy.ok());
  // Standard error 0.02 deg / sqrt(400) = 0.001 deg; allow 5 sigma.
  EXPECT_NEAR(RadToDeg(noisy->pan_offset), -0.37, 0.005);
  EXPECT_EQ(FitPanOffset({}).error().code, ErrorCode::kDegenerate);
  EXPECT_EQ(FitPanOffset({{0.0, std::nan("")}}).error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace plantshadow
