#include "plantshadow/camera/sim/mechanics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

PtzPosition Deg(double pan_deg, double tilt_deg, double zoom = 1.0) {
  return {DegToRad(pan_deg), DegToRad(tilt_deg), zoom};
}

MechanicsModel ErrorFree() {
  MechanicsModel m;
  m.pan_backlash_deg = 0.0;
  m.tilt_backlash_deg = 0.0;
  m.repeatability_at_full_speed_deg = 0.0;
  m.repeatability_at_min_speed_deg = 0.0;
  m.tilt_error_slope = 0.0;
  m.tilt_error_offset_deg = 0.0;
  m.tilt_axis_offset_deg = 0.0;
  m.pan_offset_deg = 0.0;
  return m;
}

TEST(MechanicsTest, SpeedMapsAxisSettingsLinearly) {
  MechanicsModel m;
  EXPECT_DOUBLE_EQ(AxisSpeedDegPerS(m, 1.0), 150.0);
  EXPECT_DOUBLE_EQ(AxisSpeedDegPerS(m, 0.01), 1.8);
  EXPECT_DOUBLE_EQ(AxisSpeedDegPerS(m, 0.001), 1.8);
  EXPECT_NEAR(AxisSpeedDegPerS(m, 0.505), 1.8 + 148.2 * 0.5, 1e-9);
}

TEST(MechanicsTest, TrapezoidalTime) {
  // 90 deg at 150 deg/s with 300 deg/s^2: 0.6 s cruise-equivalent + 0.5 s ramps.
  EXPECT_NEAR(TrapezoidalMoveTime(90.0, 150.0, 300.0), 1.1, 1e-12);
  // Short move never reaches full speed: 2 sqrt(D / a).
  EXPECT_NEAR(TrapezoidalMoveTime(3.0, 150.0, 300.0), 0.2, 1e-12);
  EXPECT_EQ(TrapezoidalMoveTime(0.0, 150.0, 300.0), 0.0);
}

TEST(MechanicsTest, ReportsQuantisedSetPositionAndWrapsPan) {
  PtzMechanics mech(MechanicsModel{}, 1);
  ASSERT_TRUE(mech.Move(Deg(190.004, -45.126, 2222.4), 0.5).ok());
  const PtzPosition p = mech.Reported();
  EXPECT_NEAR(RadToDeg(p.pan), -170.0, 1e-9);
  EXPECT_NEAR(RadToDeg(p.tilt), -45.13, 1e-9);
  EXPECT_EQ(p.zoom, 2222.0);
}

TEST(MechanicsTest, RejectsBadCommandsWithTypedErrors) {
  PtzMechanics mech(MechanicsModel{}, 1);
  EXPECT_EQ(mech.Move(Deg(0, 5), 0.5).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(mech.Move(Deg(0, -91), 0.5).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(mech.Move({std::nan(""), 0, 1}, 0.5).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(mech.Move(Deg(0, -10), 0.0).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(mech.Move(Deg(0, -10), 1.5).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(mech.Move(Deg(0, -10, 0.5), 0.5).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(mech.Move(Deg(0, -10, 10000), 0.5).error().code, ErrorCode::kInvalidArgument);
  // A refused command leaves the camera where it was.
  EXPECT_EQ(mech.Reported().tilt, 0.0);
}

TEST(MechanicsTest, BacklashLagsBehindTheDirectionOfTheLastMove) {
  MechanicsModel m = ErrorFree();
  m.pan_backlash_deg = 0.04;
  PtzMechanics mech(m, 3);
  ASSERT_TRUE(mech.Move(Deg(10, -30), 0.01).ok());  // toward +: stops short
  const double from_below = RadToDeg(mech.TrueAxes().pan);
  ASSERT_TRUE(mech.Move(Deg(20, -30), 0.01).ok());
  ASSERT_TRUE(mech.Move(Deg(10, -30), 0.01).ok());  // toward -: stops short from above
  const double from_above = RadToDeg(mech.TrueAxes().pan);
  EXPECT_NEAR(from_below, 10.0 - 0.02, 1e-9);
  EXPECT_NEAR(from_above, 10.0 + 0.02, 1e-9);
  EXPECT_NEAR(from_above - from_below, 0.04, 1e-9);
}

TEST(MechanicsTest, ScatterRangeGrowsWithSpeed) {
  MechanicsModel m = ErrorFree();
  m.repeatability_at_full_speed_deg = 0.11;
  m.repeatability_at_min_speed_deg = 0.02;
  auto range_at = [&](double speed) {
    PtzMechanics mech(m, 42);
    std::vector<double> pans;
    for (int i = 0; i < 50; ++i) {
      // Always approach 45 deg from the same side, as in the paper's series.
      EXPECT_TRUE(mech.Move(Deg(0, -30), speed).ok());
      EXPECT_TRUE(mech.Move(Deg(45, -30), speed).ok());
      pans.push_back(RadToDeg(mech.TrueAxes().pan) - 45.0);
    }
    const auto [lo, hi] = std::minmax_element(pans.begin(), pans.end());
    return *hi - *lo;
  };
  const double r_full = range_at(1.0);
  const double r_min = range_at(0.01);
  EXPECT_GT(r_full, 0.09);
  EXPECT_LE(r_full, 0.11);
  EXPECT_GT(r_min, 0.015);
  EXPECT_LE(r_min, 0.02);
  EXPECT_GT(r_full, 4.0 * r_min);
}

TEST(MechanicsTest, TiltFollowsEq23) {
  MechanicsModel m = ErrorFree();
  m.tilt_error_slope = 0.0132;
  m.tilt_error_offset_deg = 1.241;
  PtzMechanics mech(m, 5);
  for (double set : {-90.0, -60.0, -30.0, -5.0}) {
    ASSERT_TRUE(mech.Move(Deg(0, set), 0.5).ok());
    EXPECT_NEAR(RadToDeg(mech.TrueAxes().tilt), set + 0.0132 * set + 1.241, 1e-9) << set;
  }
  // -90 set -> -89.947 true: the axis stops 0.053 deg short of straight down.
  ASSERT_TRUE(mech.Move(Deg(0, -90), 0.5).ok());
  EXPECT_NEAR(RadToDeg(mech.TrueAxes().tilt), -89.947, 1e-9);
}

TEST(MechanicsTest, CollimationOffsetMissesThePanAxisAtNadir) {
  MechanicsModel m = ErrorFree();
  m.tilt_axis_offset_deg = 0.06;
  PtzMechanics mech(m, 5);
  ASSERT_TRUE(mech.Move(Deg(30, -90), 0.5).ok());
  const Eigen::Vector3d axis = mech.TrueCameraFromView().col(2);
  const double off_deg = RadToDeg(std::acos(std::clamp(axis.z(), -1.0, 1.0)));
  EXPECT_NEAR(off_deg, 0.06, 1e-6);
  // At the horizon it acts as a pan offset toward increasing pan.
  ASSERT_TRUE(mech.Move(Deg(30, 0), 0.5).ok());
  const Eigen::Vector3d h = mech.TrueCameraFromView().col(2);
  EXPECT_NEAR(RadToDeg(std::atan2(h.y(), h.x())), 30.06, 1e-6);
}

TEST(MechanicsTest, MoveTimeIsTheLongestAxis) {
  PtzMechanics mech(MechanicsModel{}, 1);
  const Result<double> t = mech.Move(Deg(90, -10, 1), 1.0);
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(*t, 1.1, 1e-9);
  const Result<double> z = mech.Move(Deg(90, -10, 9999), 1.0);  // zoom only, full range
  ASSERT_TRUE(z.ok());
  EXPECT_NEAR(*z, 2.5, 1e-9);
}

TEST(MechanicsTest, SameSeedSameScatter) {
  PtzMechanics a(MechanicsModel{}, 9);
  PtzMechanics b(MechanicsModel{}, 9);
  PtzMechanics c(MechanicsModel{}, 10);
  for (PtzMechanics* m : {&a, &b, &c}) ASSERT_TRUE(m->Move(Deg(33, -40), 1.0).ok());
  EXPECT_EQ(a.TrueAxes().pan, b.TrueAxes().pan);
  EXPECT_NE(a.TrueAxes().pan, c.TrueAxes().pan);
}

TEST(MechanicsTest, ModelCheckNamesTheField) {
  MechanicsModel m;
  m.frame_rate_hz = 0.0;
  const Status s = CheckMechanicsModel(m);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("frame_rate_hz"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow

namespace plantshadow {
namespace {

TEST(MechanicsProgressTest, TrapezoidalProgressIntegratesTheSpeedProfile) {
  for (const double d : {0.0, 0.05, 1.0, 90.0}) {  // triangular and trapezoidal profiles
    const double v = 150.0, a = 300.0;
    const double total = TrapezoidalMoveTime(d, v, a);
    EXPECT_EQ(TrapezoidalProgress(d, v, a, -1.0), 0.0);
    EXPECT_DOUBLE_EQ(TrapezoidalProgress(d, v, a, total + 1.0), d);
    // Numerically: the speed never exceeds v, the acceleration never exceeds a, and
    // the curve is continuous and symmetric (half the way at half the time).
    EXPECT_NEAR(TrapezoidalProgress(d, v, a, 0.5 * total), 0.5 * d, 1e-9 * (1 + d));
    const double dt = total / 2000.0;
    double last_s = 0.0, last_speed = 0.0;
    for (int i = 1; i <= 2000 && d > 0; ++i) {
      const double s = TrapezoidalProgress(d, v, a, i * dt);
      const double speed = (s - last_s) / dt;
      EXPECT_LE(speed, v * (1 + 1e-6)) << d << " at " << i * dt;
      EXPECT_GE(speed, -1e-9);
      EXPECT_LE(std::abs(speed - last_speed), a * dt * 1.01 + 1e-9) << d << " at " << i * dt;
      last_s = s;
      last_speed = speed;
    }
  }
}

}  // namespace
}  // namespace plantshadow
