// End to end: a whole capture (rough scan, fine scan, solve) through the real
// drivers over loopback HTTP against the emulator serving the virtual camera gives
// the facility poses of the same capture on the virtual camera directly.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "plantshadow/calibrate/motion_latency.h"
#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/camera/emulator/personality.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/capture/capture.h"
#include "plantshadow/camera/factory/camera_factory.h"
#include "plantshadow/capture/resume.h"
#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/camera/emulator/camera_emulator.h"
#include "plantshadow/testing/detector_test_util.h"
#include "plantshadow/testing/onvif_schema_test_util.h"

namespace plantshadow {
namespace {

using vision_test::SharedDetector;

constexpr const char* kCaptureUser = "operator";
constexpr const char* kCapturePassword = "capture-pw-7";
constexpr unsigned kSeed = 11;

// paper-line with the sensor's noise and exposure flicker off: they are drawn per
// frame, and the emulator takes frames the direct capture does not (its stream,
// its snapshots' pacing), so with them on the two captures would see different
// draws. A mark's measured height follows its quad's size, which two draws of
// 2-grey-level noise move by ~1 mm on paper-line: that is the camera, not the drivers.
Plant PaperLine() {
  Plant plant = LoadScenario("paper-line").value();
  plant.simulation->seed = kSeed;
  plant.simulation->imaging.noise_sigma = 0.0;
  plant.simulation->imaging.exposure_variation = 0.0;
  return plant;
}

std::unique_ptr<CameraEmulator> Serve(PtzCamera& camera, CameraEmulatorOptions::Protocol protocol,
                                      CameraEmulatorOptions options = {}) {
  options.protocol = protocol;
  options.user = kCaptureUser;
  options.password = kCapturePassword;
  options.time_scale = 0.005;
  auto emulator = CameraEmulator::Start(camera, options);
  PS_CHECK(emulator.ok(), emulator.ok() ? "" : emulator.error().ToString());
  return std::move(emulator).value();
}

OpenCameraOptions FastDrivers() {
  OpenCameraOptions o;
  // The emulator plays a 1 s motion-start delay back in 5 ms (time scale 0.005).
  o.vapix.motion_start_timeout_s = 0.25;
  o.onvif.motion_start_timeout_s = 0.25;
  o.vapix.poll_interval_s = 0.002;
  o.vapix.settle_delay_s = 0.0;  // the emulator's frames are rendered at rest
  o.vapix.http.backoff_initial_s = 0.01;
  o.onvif.poll_interval_s = 0.002;
  o.onvif.settle_delay_s = 0.0;
  o.onvif.http.backoff_initial_s = 0.01;
  return o;
}

std::string Uri(const char* scheme, const CameraEmulator& emulator) {
  return std::string(scheme) + "://" + kCaptureUser + "@127.0.0.1:" + std::to_string(emulator.port());
}

// The virtual camera with each frame passed through the JPEG encoding the emulator
// applies (same quality, same codec) and the drivers' grey decoding: the direct
// capture sees the very pixels the drivers see. Without it the comparison also
// measures JPEG noise: it moves rough-scan tag centres by up to 0.07 px, which can
// flip a fine view's aim by one 0.01 deg step and with it the virtual camera's error
// for that move (seen with -O2: one facility 0.8 mm / 0.10 deg off, in every
// protocol alike), which says nothing about the drivers.
class JpegRoundTrip final : public PtzCamera {
 public:
  explicit JpegRoundTrip(std::unique_ptr<PtzCamera> camera) : camera_(std::move(camera)) {}
  Status MoveAbsolute(const PtzPosition& target, double speed) override {
    return camera_->MoveAbsolute(target, speed);
  }
  Status WaitUntilIdle(double timeout_s) override { return camera_->WaitUntilIdle(timeout_s); }
  Result<PtzPosition> GetPosition() override { return camera_->GetPosition(); }
  Result<PtzLimits> GetLimits() override { return camera_->GetLimits(); }
  Result<Frame> GrabFrame() override {
    auto frame = camera_->GrabFrame();
    if (!frame.ok()) return frame;
    std::vector<unsigned char> bytes;
    PS_CHECK(cv::imencode(".jpg", frame->image, bytes,
                          {cv::IMWRITE_JPEG_QUALITY, CameraEmulatorOptions{}.jpeg_quality}),
             "JPEG encoding");
    frame->image = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
    return frame;
  }
  Clock& clock() override { return camera_->clock(); }
  std::string Describe() const override { return camera_->Describe(); }

 private:
  std::unique_ptr<PtzCamera> camera_;
};

const CaptureResult& DirectCapture() {
  static const CaptureResult result = [] {
    const Plant plant = PaperLine();
    auto sim = OpenCamera(plant, "sim:", kSeed);
    PS_CHECK(sim.ok(), "sim camera");
    JpegRoundTrip camera(std::move(sim).value());
    // The emulator takes one frame when it starts (its first stream frame): the
    // same here, so both virtual cameras have the same history.
    PS_CHECK(camera.GrabFrame().ok(), "sim frame");
    auto capture = RunCapture(plant, camera, SharedDetector(), {});
    PS_CHECK(capture.ok(), capture.ok() ? "" : capture.error().ToString());
    return *capture;
  }();
  return result;
}

void ExpectSamePoses(const CaptureResult& a, const CaptureResult& b) {
  ASSERT_EQ(a.solution.shadow.facilities.size(), b.solution.shadow.facilities.size());
  for (size_t i = 0; i < a.solution.shadow.facilities.size(); ++i) {
    const auto& fa = a.solution.shadow.facilities[i];
    const auto& fb = b.solution.shadow.facilities[i];
    ASSERT_EQ(fa.id, fb.id);
    const double dxy = (fa.plant_from_facility.position - fb.plant_from_facility.position).head<2>().norm();
    const double dyaw =
        std::abs(std::remainder(fa.plant_from_facility.yaw - fb.plant_from_facility.yaw, 2 * kPi));
    EXPECT_LT(dxy, 0.001) << fa.id;
    EXPECT_LT(RadToDeg(dyaw), 0.05) << fa.id;
    std::cout << fa.id << ": dxy " << dxy * 1000 << " mm, dyaw " << RadToDeg(dyaw) << " deg\n";
  }
}

struct CaptureRun {
  CaptureResult capture;
  CameraEmulator::Stats stats;
  double wall_s = 0;
  int short_warnings = 0;  // "stopped ... short of the target" on stderr
  double latency_s = 0;    // the command-to-motion latency calibrate measured (on a twin)
  onvif_schema_test::SchemaReport schema;  // ONVIF: every request and reply of the capture
};

// Every SOAP message of a capture against the official schemas (xmllint).
onvif_schema_test::SchemaReport CheckSchemas(const std::vector<std::string>& messages, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("ps_onvif_schema_" + std::to_string(::getpid()) + "_" + name);
  const onvif_schema_test::SchemaSet set = onvif_schema_test::PrepareSchemas(dir);
  onvif_schema_test::SchemaReport report;
  if (!set.error.empty()) {
    report.failure = set.error;
    return report;
  }
  report = onvif_schema_test::Validate(set, messages, dir);
  std::filesystem::remove_all(dir);
  return report;
}

// The personality's command-to-motion latency as `calibrate` measures it, on a twin
// of the served camera (the capture's own virtual camera keeps its move history, so
// that its capture is comparable with the direct one).
MotionLatencyResult MeasureLatencyOnTwin(const Plant& plant, const CameraEmulatorOptions& options, bool onvif) {
  auto twin = SimPtzCamera::Create(plant);
  PS_CHECK(twin.ok(), "sim camera");
  auto emulator = Serve(**twin, onvif ? CameraEmulatorOptions::Protocol::kOnvif : CameraEmulatorOptions::Protocol::kVapix,
                        options);
  ::setenv(kCameraPasswordEnv, kCapturePassword, 1);
  auto camera = OpenCamera(plant, Uri(onvif ? "onvif" : "vapix", *emulator), FastDrivers());
  ::unsetenv(kCameraPasswordEnv);
  PS_CHECK(camera.ok(), camera.ok() ? "" : camera.error().ToString());
  MotionLatencyOptions latency_options;
  latency_options.moves = 3;
  latency_options.poll_interval_s = 0.001;
  auto latency = MeasureMotionLatency(**camera, latency_options);
  PS_CHECK(latency.ok(), latency.ok() ? "" : latency.error().ToString());
  std::cout << "latency samples (ms):";
  for (double s : latency->samples_s) std::cout << " " << s * 1000;
  std::cout << "\n";
  return *latency;
}

CaptureRun CaptureThrough(const std::string& personality_name) {
  const Plant plant = PaperLine();
  auto served = SimPtzCamera::Create(plant);
  PS_CHECK(served.ok(), "sim camera");
  // "blocking-onvif": the blocking behaviour over ONVIF.
  const Personality personality =
      FindPersonality(personality_name == "blocking-onvif" ? "blocking" : personality_name).value();
  CameraEmulatorOptions options;
  options.behaviour = personality.behaviour;
  // At time scale 0.005 a capture takes under 2 s of wall time, where the real one
  // takes minutes: the nonce lives 0.4 s here so that the capture outlives several.
  if (personality_name == "digest-onvif") options.behaviour.digest_nonce_lifetime_s = 0.4;
  const bool onvif = personality.onvif || personality_name == "blocking-onvif";
  // The drivers wait for a move to begin as long as the calibrated profile says.
  const MotionLatencyResult latency = MeasureLatencyOnTwin(plant, options, onvif);
  OpenCameraOptions drivers = FastDrivers();
  UseCameraProfile(latency.ApplyTo(DefaultCameraProfile()), &drivers);
  options.record_soap = onvif;
  auto emulator = Serve(**served, onvif ? CameraEmulatorOptions::Protocol::kOnvif
                                        : CameraEmulatorOptions::Protocol::kVapix,
                        options);
  ::setenv(kCameraPasswordEnv, kCapturePassword, 1);
  auto camera = OpenCamera(plant, Uri(onvif ? "onvif" : "vapix", *emulator), drivers);
  ::unsetenv(kCameraPasswordEnv);
  PS_CHECK(camera.ok(), camera.ok() ? "" : camera.error().ToString());
  PS_CHECK((*camera)->Describe().find(kCapturePassword) == std::string::npos, "the password leaked");
  ::testing::internal::CaptureStderr();
  const auto start = std::chrono::steady_clock::now();
  auto capture = RunCapture(plant, **camera, SharedDetector(), {});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string log = ::testing::internal::GetCapturedStderr();
  PS_CHECK(capture.ok(), capture.ok() ? "" : capture.error().ToString());
  CaptureRun run{std::move(*capture), emulator->stats(), wall, 0, latency.max_s, {}};
  if (onvif) run.schema = CheckSchemas(emulator->RecordedSoap(), personality_name);
  for (std::size_t at = log.find("short of the target"); at != std::string::npos;
       at = log.find("short of the target", at + 1)) {
    ++run.short_warnings;
  }
  return run;
}

// The blocking emulator's capture of each protocol, the wall-time reference.
const CaptureRun& BlockingRun(bool onvif) {
  static const CaptureRun vapix = CaptureThrough("blocking");
  static const CaptureRun onvif_run = CaptureThrough("blocking-onvif");
  return onvif ? onvif_run : vapix;
}

class CaptureThroughEmulator : public ::testing::TestWithParam<std::string> {};

// paper-line through each personality: the same poses as on sim: (8 of 8 facilities
// within 1 mm / 0.05 deg), no "stopped short" warning, no request with two
// credential levels, and within 1.5 x the blocking emulator's wall time.
TEST_P(CaptureThroughEmulator, GivesTheSamePosesAsTheVirtualCameraDirectly) {
  const CaptureResult& direct = DirectCapture();
  const std::string name = GetParam();
  const bool onvif = name == "blocking-onvif" || (name != "blocking" && FindPersonality(name).value().onvif);
  const CaptureRun run = name.rfind("blocking", 0) == 0 ? BlockingRun(onvif) : CaptureThrough(name);
  EXPECT_EQ(run.capture.observations.clock, "wall");
  EXPECT_EQ(run.capture.observations.missing_tags, direct.observations.missing_tags);
  EXPECT_EQ(ObservationsToJson(run.capture.observations).find(kCapturePassword), std::string::npos);
  EXPECT_EQ(run.short_warnings, 0);
  EXPECT_EQ(run.stats.double_credentials, 0);
  // The measured latency covers the personality's start delay (played back at time scale 0.005).
  const double delay = name.rfind("blocking", 0) == 0 ? 0.0 : FindPersonality(name).value().behaviour.motion_start_delay_s;
  EXPECT_GE(run.latency_s, 0.5 * 0.005 * delay) << "the measurement missed the start delay";
  std::cout << name << ": measured command-to-motion latency " << run.latency_s * 1000 << " ms (start delay "
            << 5 * delay << " ms wall)\n";
  if (name == "strict-onvif" || name == "axis-onvif" || name == "digest-onvif") {
    EXPECT_EQ(run.stats.empty_posts, 0) << "a body-less Digest probe reached the camera";
  }
  if (name == "digest-onvif") {  // HTTP Digest only, SHA-256, stale nonces
    EXPECT_EQ(run.stats.digest_replays, 0);
    EXPECT_GT(run.stats.stale_nonces, 0) << "the capture should outlive a nonce";
    EXPECT_LE(run.stats.digest_challenges, run.stats.stale_nonces + 2) << "the nonce was not kept";
    std::cout << name << ": " << run.stats.digest_challenges << " Digest challenges, " << run.stats.stale_nonces
              << " of them stale\n";
  }
  EXPECT_EQ(run.stats.interrupted_moves, 0) << "a command cut the previous move short";
  if (onvif) {
    EXPECT_EQ(run.schema.failure, "");
    EXPECT_GT(run.schema.messages, 100);
    EXPECT_EQ(run.schema.invalid, 0) << run.schema.errors;
    std::cout << name << ": " << run.schema.messages << " SOAP messages, " << run.schema.invalid
              << " schema-invalid\n";
  }
  ExpectSamePoses(direct, run.capture);
  // The wall time is mostly detection and rendering CPU, which the shared machine's
  // load moves by 3x within minutes: the reference is a blocking run taken right after it.
  const double reference = name.rfind("blocking", 0) == 0 ? run.wall_s
                                                           : CaptureThrough(onvif ? "blocking-onvif" : "blocking").wall_s;
  std::cout << name << ": " << run.stats.requests << " requests, " << run.stats.moves << " moves, wall "
            << run.wall_s << " s (blocking " << reference << " s)\n";
  EXPECT_LT(run.wall_s, 1.5 * reference) << "wall time against the blocking emulator's, taken right after";
}

INSTANTIATE_TEST_SUITE_P(Personalities, CaptureThroughEmulator,
                         ::testing::Values("blocking", "axis-m5525e-vapix", "blocking-onvif", "axis-onvif",
                                           "generic-onvif", "strict-onvif", "digest-onvif"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n) {
                             if (c == '-') c = '_';
                           }
                           return n;
                         });

// Every 7th request answered with HTTP 500 and the stream dropped every 20 frames:
// the drivers' retries and the stream reader's reconnects carry the capture through
// to the same poses.
TEST(CaptureThroughEmulatorWithFaults, RetriedFaultsDoNotChangeTheResult) {
  const CaptureResult& direct = DirectCapture();
  const Plant plant = PaperLine();
  auto served = SimPtzCamera::Create(plant);
  ASSERT_TRUE(served.ok());
  CameraEmulatorOptions faults;
  faults.fail_every = 7;
  faults.drop_stream_after = 20;
  auto emulator = Serve(**served, CameraEmulatorOptions::Protocol::kVapix, faults);
  OpenCameraOptions drivers = FastDrivers();
  drivers.vapix.use_stream = true;  // the live-view reader runs and is dropped too
  ::setenv(kCameraPasswordEnv, kCapturePassword, 1);
  auto camera = OpenCamera(plant, Uri("vapix", *emulator), drivers);
  ::unsetenv(kCameraPasswordEnv);
  ASSERT_TRUE(camera.ok()) << camera.error().ToString();
  auto capture = RunCapture(plant, **camera, SharedDetector(), {});
  ASSERT_TRUE(capture.ok()) << capture.error().ToString();
  EXPECT_GT(emulator->stats().injected_failures, 10);
  EXPECT_GT(emulator->stats().stream_drops, 0);
  ExpectSamePoses(direct, *capture);
}

// A camera whose stream lags (each MJPEG part leaves the camera 80 ms after it was
// taken: an encoder and network pipeline, or a client reading the stream late, as
// on a busy machine or network) while position readings answer at once: parts taken
// before or during a move arrive after the driver has seen the camera at rest. The
// driver (with the stream reader running) must measure only images taken after the
// rest reading, so the poses are those of the virtual camera directly.
TEST(CaptureThroughEmulatorWithFaults, LaggingStreamDoesNotChangeTheResult) {
  const CaptureResult& direct = DirectCapture();
  const Plant plant = PaperLine();
  auto served = SimPtzCamera::Create(plant);
  ASSERT_TRUE(served.ok());
  CameraEmulatorOptions slow;
  slow.stream_delay_ms = 80;
  auto emulator = Serve(**served, CameraEmulatorOptions::Protocol::kVapix, slow);
  OpenCameraOptions drivers = FastDrivers();
  drivers.vapix.use_stream = true;
  ::setenv(kCameraPasswordEnv, kCapturePassword, 1);
  auto camera = OpenCamera(plant, Uri("vapix", *emulator), drivers);
  ::unsetenv(kCameraPasswordEnv);
  ASSERT_TRUE(camera.ok()) << camera.error().ToString();
  auto capture = RunCapture(plant, **camera, SharedDetector(), {});
  ASSERT_TRUE(capture.ok()) << capture.error().ToString();
  EXPECT_GT(emulator->stats().frames_streamed, 0) << "the stream ran during the capture";
  EXPECT_EQ(capture->observations.missing_tags, direct.observations.missing_tags);
  ExpectSamePoses(direct, *capture);
}

}  // namespace
}  // namespace plantshadow
