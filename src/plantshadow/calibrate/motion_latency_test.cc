#include "plantshadow/calibrate/motion_latency.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "plantshadow/camera/emulator/camera_emulator.h"
#include "plantshadow/camera/emulator/personality.h"
#include "plantshadow/camera/onvif/onvif_camera.h"
#include "plantshadow/camera/ptz_position.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/camera/vapix/vapix_camera.h"
#include "plantshadow/core/units.h"
#include "plantshadow/testing/sim_test_plant.h"

namespace plantshadow {
namespace {

constexpr const char* kLatencyUser = "operator";
constexpr const char* kLatencyPassword = "latency-pw-5";

// A served virtual camera behind the emulator with one personality, at time scale 1:
// its motion-start delay is played back in real seconds.
struct ServedCamera {
  std::unique_ptr<SimPtzCamera> sim;
  std::unique_ptr<CameraEmulator> emulator;
  bool onvif = false;
};

ServedCamera Serve(const std::string& personality) {
  ServedCamera s;
  auto sim = SimPtzCamera::Create(sim_test::TestPlant());
  PS_CHECK(sim.ok(), "sim camera");
  s.sim = std::move(sim).value();
  const Personality p = FindPersonality(personality).value();
  s.onvif = p.onvif;
  CameraEmulatorOptions options;
  options.protocol =
      p.onvif ? CameraEmulatorOptions::Protocol::kOnvif : CameraEmulatorOptions::Protocol::kVapix;
  options.behaviour = p.behaviour;
  options.user = kLatencyUser;
  options.password = kLatencyPassword;
  options.time_scale = 1.0;
  auto emulator = CameraEmulator::Start(*s.sim, options);
  PS_CHECK(emulator.ok(), emulator.ok() ? "" : emulator.error().ToString());
  s.emulator = std::move(emulator).value();
  return s;
}

// The real driver, waiting `start_timeout_s` for a move to begin.
std::unique_ptr<PtzCamera> Driver(const ServedCamera& s, double start_timeout_s) {
  if (s.onvif) {
    OnvifOptions o;
    o.poll_interval_s = 0.005;
    o.settle_delay_s = 0.0;
    o.motion_start_timeout_s = start_timeout_s;
    auto camera = std::make_unique<OnvifCamera>("127.0.0.1", s.emulator->port(), "/onvif/device_service",
                                                kLatencyUser, kLatencyPassword, o);
    PS_CHECK(camera->Connect().ok(), "ONVIF connect");
    return camera;
  }
  VapixOptions o;
  o.poll_interval_s = 0.005;
  o.settle_delay_s = 0.0;
  o.motion_start_timeout_s = start_timeout_s;
  auto camera =
      std::make_unique<VapixCamera>("127.0.0.1", s.emulator->port(), kLatencyUser, kLatencyPassword, o);
  PS_CHECK(camera->Connect().ok(), "VAPIX connect");
  return camera;
}

// Moves through the driver; returns how many ended away from their target, and
// counts the "stopped short" warnings.
int MovesOffTarget(PtzCamera& camera, int moves, int* short_warnings) {
  ::testing::internal::CaptureStderr();
  int off = 0;
  for (int k = 0; k < moves; ++k) {
    auto at = camera.GetPosition();
    PS_CHECK(at.ok(), "position");
    PtzPosition target = *at;
    target.pan = std::remainder(at->pan + DegToRad(k % 2 == 0 ? 5.0 : -3.0), 2 * kPi);
    target.tilt = at->tilt + DegToRad(k % 2 == 0 ? -2.0 : 1.0);
    PS_CHECK(camera.MoveAbsolute(target, 1.0).ok(), "move");
    PS_CHECK(camera.WaitUntilIdle(10.0).ok(), "wait");
    auto rest = camera.GetPosition();
    PS_CHECK(rest.ok(), "position");
    if (!AtTarget(*rest, target, 0.01)) ++off;
  }
  const std::string log = ::testing::internal::GetCapturedStderr();
  *short_warnings = 0;
  for (auto at = log.find("short of the target"); at != std::string::npos;
       at = log.find("short of the target", at + 1))
    ++*short_warnings;
  return off;
}

struct LatencyCase {
  const char* personality;
  double delay_s;  // the personality's motion-start delay
};

class MotionLatencyAgainstPersonalities : public ::testing::TestWithParam<LatencyCase> {};

// calibrate measures each personality's start delay (an upper bound: the delay plus
// up to a poll and a reading's round trip), and the drivers that wait what the
// profile then says (MotionStartTimeout) end every move at its target, no move
// declared at rest before it began, no "stopped short".
TEST_P(MotionLatencyAgainstPersonalities, MeasuredLatencyKeepsTheDriversWaitingForTheStart) {
  const LatencyCase c = GetParam();
  const ServedCamera served = Serve(c.personality);
  auto camera = Driver(served, 2.0);
  MotionLatencyOptions options;
  options.moves = 3;
  auto latency = MeasureMotionLatency(*camera, options);
  ASSERT_TRUE(latency.ok()) << latency.error().ToString();
  ASSERT_EQ(latency->samples_s.size(), 3u);
  for (double s : latency->samples_s) {
    // The emulator's delay runs from its answer to the command, which reaches the driver up to
    // tens of ms later on a loaded machine.
    EXPECT_GE(s, c.delay_s - 0.05) << "motion seen before the camera's delay";
    EXPECT_LT(s, c.delay_s + 0.25) << "the first motion was seen late";
  }
  EXPECT_LE(latency->median_s, latency->max_s);
  const CameraProfile profile = latency->ApplyTo(DefaultCameraProfile());
  ASSERT_TRUE(profile.Check().ok());
  const double timeout = MotionStartTimeout(profile, 2.0);
  std::cout << c.personality << ": latency median " << latency->median_s << " s, max " << latency->max_s
            << " s -> start timeout " << timeout << " s\n";
  auto measured = Driver(served, timeout);
  int short_warnings = -1;
  EXPECT_EQ(MovesOffTarget(*measured, 2, &short_warnings), 0);
  EXPECT_EQ(short_warnings, 0);
}

INSTANTIATE_TEST_SUITE_P(Delays, MotionLatencyAgainstPersonalities,
                         ::testing::Values(LatencyCase{"axis-m5525e-vapix", 0.3},
                                           LatencyCase{"axis-onvif", 0.6}, LatencyCase{"strict-onvif", 1.0}),
                         [](const auto& param_info) {
                           std::string n = param_info.param.personality;
                           for (char& ch : n) {
                             if (ch == '-') ch = '_';
                           }
                           return n;
                         });

// The control: a profile that understates the 1 s camera's latency (0 s measured
// -> 0.25 s wait) lets the driver take the old position for rest — what the
// measurement prevents.
TEST(MotionLatency, AnUnderstatedLatencyDeclaresRestBeforeTheMove) {
  const ServedCamera served = Serve("strict-onvif");
  CameraProfile understated = DefaultCameraProfile();
  understated.motion_start_latency_s = 0.0;
  auto camera = Driver(served, MotionStartTimeout(understated, 2.0));
  int short_warnings = 0;
  EXPECT_EQ(MovesOffTarget(*camera, 1, &short_warnings), 1);
  EXPECT_EQ(short_warnings, 1);
}

// A camera that never moves: a kTimeout naming the camera, not a hang.
class StuckCamera final : public PtzCamera {
 public:
  Status MoveAbsolute(const PtzPosition&, double) override { return Status::Ok(); }
  Status WaitUntilIdle(double) override { return Status::Ok(); }
  Result<PtzPosition> GetPosition() override { return PtzPosition{0.1, -0.5, 1.0}; }
  Result<PtzLimits> GetLimits() override { return PtzLimits{}; }
  Result<Frame> GrabFrame() override { return MakeError(ErrorCode::kCamera, "no frames"); }
  Clock& clock() override { return clock_; }
  std::string Describe() const override { return "stuck://cam"; }

 private:
  VirtualClock clock_;
};

TEST(MotionLatency, ACameraThatNeverMovesIsATimeout) {
  StuckCamera camera;
  MotionLatencyOptions options;
  options.timeout_s = 1.0;
  auto latency = MeasureMotionLatency(camera, options);
  ASSERT_FALSE(latency.ok());
  EXPECT_EQ(latency.error().code, ErrorCode::kTimeout);
  EXPECT_NE(latency.error().message.find("stuck://cam showed no motion within 1.000 s"), std::string::npos)
      << latency.error().message;
  options.moves = 0;
  EXPECT_FALSE(MeasureMotionLatency(camera, options).ok());
}

}  // namespace
}  // namespace plantshadow
