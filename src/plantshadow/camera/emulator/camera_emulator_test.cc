#include "plantshadow/camera/emulator/camera_emulator.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <thread>
#include <utility>
#include <vector>

#include <curl/curl.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <iostream>

#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/camera/http/http_client.h"
#include "plantshadow/camera/onvif/onvif_camera.h"
#include "plantshadow/camera/onvif/onvif_soap.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/testing/npm_test_util.h"
#include "plantshadow/testing/sim_test_plant.h"
#include "plantshadow/camera/vapix/vapix_camera.h"
#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

using sim_test::AimAt;
using sim_test::TestPlant;

constexpr const char* kUser = "operator";
constexpr const char* kPassword = "emulator-pw-1";

std::unique_ptr<SimPtzCamera> MakeSim() {
  auto camera = SimPtzCamera::Create(TestPlant());
  PS_CHECK(camera.ok(), camera.ok() ? "" : camera.error().ToString());
  return std::move(camera).value();
}

std::unique_ptr<CameraEmulator> StartEmulator(PtzCamera& camera, CameraEmulatorOptions::Protocol protocol,
                                              CameraEmulatorOptions options = {}) {
  options.protocol = protocol;
  options.user = kUser;
  options.password = kPassword;
  if (options.time_scale == 1.0) options.time_scale = 0.02;
  auto emulator = CameraEmulator::Start(camera, options);
  PS_CHECK(emulator.ok(), emulator.ok() ? "" : emulator.error().ToString());
  return std::move(emulator).value();
}

VapixOptions FastVapix() {
  VapixOptions o;
  o.poll_interval_s = 0.002;
  o.settle_delay_s = 0.0;
  o.use_stream = true;  // the live-view reader runs beside the measurements
  o.http.timeout_s = 3;
  o.http.backoff_initial_s = 0.01;
  return o;
}

OnvifOptions FastOnvif() {
  OnvifOptions o;
  o.poll_interval_s = 0.002;
  o.settle_delay_s = 0.0;
  o.http.timeout_s = 3;
  o.http.backoff_initial_s = 0.01;
  return o;
}

std::vector<PtzPosition> Targets(const Plant& plant) {
  std::vector<PtzPosition> out;
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(13, 7.5, 0), Eigen::Vector3d(7, 5, 0), Eigen::Vector3d(10.1, 9.1, 1)}) {
    const PanTilt aim = AimAt(plant, x);
    out.push_back({aim.pan, aim.tilt, 3000.0});
  }
  return out;
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat ga = a, gb = b;
  if (a.size() != b.size() || a.type() != b.type()) return 1e9;
  cv::Mat diff;
  cv::absdiff(ga, gb, diff);
  return cv::mean(diff)[0];
}

// The same moves on a SimPtzCamera directly and through emulator + driver give
// the same positions and (up to JPEG) the same frames.
// `direct` must have taken the emulator's start-up frame too (same camera-clock history).
void ExpectSameAsDirect(PtzCamera& driver, PtzCamera& direct, const Plant& plant) {
  for (const PtzPosition& target : Targets(plant)) {
    ASSERT_TRUE(direct.MoveAbsolute(target, 0.5).ok());
    ASSERT_TRUE(direct.WaitUntilIdle(60).ok());
    auto direct_frame = direct.GrabFrame();
    ASSERT_TRUE(direct_frame.ok());
    const Status moved = driver.MoveAbsolute(target, 0.5);
    ASSERT_TRUE(moved.ok()) << moved.error().ToString();
    const Status idle = driver.WaitUntilIdle(10);
    ASSERT_TRUE(idle.ok()) << idle.error().ToString();
    auto frame = driver.GrabFrame();
    ASSERT_TRUE(frame.ok()) << frame.error().ToString();
    EXPECT_NEAR(frame->position.pan, direct_frame->position.pan, 2e-6);
    EXPECT_NEAR(frame->position.tilt, direct_frame->position.tilt, 2e-6);
    EXPECT_NEAR(frame->position.zoom, direct_frame->position.zoom, 0.5);
    cv::Mat grey = direct_frame->image;
    ASSERT_EQ(grey.channels(), 1) << "the virtual camera renders grey";
    EXPECT_LT(MeanAbsDiff(frame->image, grey), 1.5) << "the frame is not the one rendered after the move";
  }
}

TEST(CameraEmulatorTest, VapixDriverSeesWhatTheSimSees) {
  const Plant plant = TestPlant();
  auto served = MakeSim();
  auto direct = MakeSim();
  ASSERT_TRUE(direct->GrabFrame().ok());  // as the emulator does at start
  auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kVapix);
  VapixCamera camera("127.0.0.1", emulator->port(), kUser, kPassword, FastVapix());
  const Status connected = camera.Connect();
  ASSERT_TRUE(connected.ok()) << connected.error().ToString();
  auto limits = camera.GetLimits();
  ASSERT_TRUE(limits.ok());
  EXPECT_TRUE(limits->endless_pan);
  EXPECT_NEAR(limits->min_tilt, -std::numbers::pi / 2, 1e-9);
  ExpectSameAsDirect(camera, *direct, plant);
  EXPECT_EQ(camera.snapshot_frames(), static_cast<long>(Targets(plant).size()));
  EXPECT_TRUE(camera.NewestStreamFrame().has_value()) << "the MJPEG reader received the stream";
  EXPECT_NEAR(emulator->stats().camera_time_s, served->clock().Now(), 1e-9);
  EXPECT_EQ(camera.Describe().find(kPassword), std::string::npos);
}

TEST(CameraEmulatorTest, OnvifDriverSeesWhatTheSimSees) {
  const Plant plant = TestPlant();
  auto served = MakeSim();
  auto direct = MakeSim();
  ASSERT_TRUE(direct->GrabFrame().ok());  // as the emulator does at start
  auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kOnvif);
  for (bool spherical : {true, false}) {
    OnvifOptions options = FastOnvif();
    options.prefer_spherical_degrees = spherical;
    OnvifCamera camera("127.0.0.1", emulator->port(), "/onvif/device_service", kUser, kPassword, options);
    const Status connected = camera.Connect();
    ASSERT_TRUE(connected.ok()) << connected.error().ToString();
    EXPECT_EQ(camera.uses_spherical_degrees(), spherical);
    EXPECT_EQ(camera.profile_token(), "profile_1");
    ExpectSameAsDirect(camera, *direct, plant);
  }
}

// MoveStatus is optional in ONVIF: a camera without it reads IDLE at once, also
// during a move. The driver must wait for the position to show the camera stopped,
// or its snapshot shows the camera before the move.
TEST(CameraEmulatorTest, OnvifDriverWithoutMoveStatusWaitsForThePosition) {
  const Plant plant = TestPlant();
  auto served = MakeSim();
  auto direct = MakeSim();
  ASSERT_TRUE(direct->GrabFrame().ok());  // as the emulator does at start
  CameraEmulatorOptions options;
  options.onvif_move_status = false;
  auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kOnvif, options);
  OnvifCamera camera("127.0.0.1", emulator->port(), "/onvif/device_service", kUser, kPassword, FastOnvif());
  const Status connected = camera.Connect();
  ASSERT_TRUE(connected.ok()) << connected.error().ToString();
  ExpectSameAsDirect(camera, *direct, plant);
}

TEST(CameraEmulatorTest, WrongPasswordIsAClearAuthErrorNotAHang) {
  auto served = MakeSim();
  for (auto protocol : {CameraEmulatorOptions::Protocol::kVapix, CameraEmulatorOptions::Protocol::kOnvif}) {
    auto emulator = StartEmulator(*served, protocol);
    const auto start = std::chrono::steady_clock::now();
    Status connected;
    if (protocol == CameraEmulatorOptions::Protocol::kVapix) {
      VapixCamera camera("127.0.0.1", emulator->port(), kUser, "wrong", FastVapix());
      connected = camera.Connect();
    } else {
      OnvifCamera camera("127.0.0.1", emulator->port(), "/onvif/device_service", kUser, "wrong", FastOnvif());
      connected = camera.Connect();
    }
    ASSERT_FALSE(connected.ok());
    EXPECT_EQ(connected.error().code, ErrorCode::kAuth) << connected.error().ToString();
    EXPECT_NE(connected.error().message.find(kUser), std::string::npos);
    EXPECT_EQ(connected.error().message.find("wrong"), std::string::npos) << "the password leaked";
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
    EXPECT_GT(emulator->stats().auth_rejections, 0);
  }
}

TEST(CameraEmulatorTest, InjectedFaultsAreSurvivedOrReported) {
  const Plant plant = TestPlant();
  auto served = MakeSim();
  CameraEmulatorOptions faults;
  faults.fail_every = 3;
  faults.latency_ms = 2;
  faults.drop_stream_after = 2;
  auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kVapix, faults);
  VapixCamera camera("127.0.0.1", emulator->port(), kUser, kPassword, FastVapix());
  ASSERT_TRUE(camera.Connect().ok());
  for (const PtzPosition& target : Targets(plant)) {
    const Status moved = camera.MoveAbsolute(target, 1.0);
    ASSERT_TRUE(moved.ok()) << moved.error().ToString();
    ASSERT_TRUE(camera.WaitUntilIdle(10).ok());
    auto frame = camera.GrabFrame();
    ASSERT_TRUE(frame.ok()) << frame.error().ToString();
    EXPECT_NEAR(frame->position.pan, std::remainder(target.pan, 2 * std::numbers::pi), DegToRad(0.006));
  }
  EXPECT_GT(emulator->stats().injected_failures, 0);
  EXPECT_GT(emulator->stats().stream_drops, 0);

  // Every request failing: the error names camera, step and the last reply.
  CameraEmulatorOptions broken;
  broken.fail_every = 1;
  auto dead = StartEmulator(*served, CameraEmulatorOptions::Protocol::kOnvif, broken);
  OnvifCamera onvif("127.0.0.1", dead->port(), "/onvif/device_service", kUser, kPassword, FastOnvif());
  const Status connected = onvif.Connect();
  ASSERT_FALSE(connected.ok());
  EXPECT_EQ(connected.error().code, ErrorCode::kCamera);
  EXPECT_NE(connected.error().message.find("onvif://operator@127.0.0.1"), std::string::npos);
  EXPECT_NE(connected.error().message.find("GetSystemDateAndTime"), std::string::npos);
  EXPECT_NE(connected.error().message.find("HTTP 500"), std::string::npos) << connected.error().message;
}

// A snapshot cut short (every 2nd here): the drivers' checked decoding
// (jpeg_image.h -> vision DecodeImage) refuses it with an error naming the camera,
// the step and the truncation (OpenCV alone decodes it to grey padding: no tags,
// no error); the next snapshot is fine again.
TEST(CameraEmulatorTest, ATruncatedSnapshotIsAClearErrorNotACrash) {
  auto served = MakeSim();
  CameraEmulatorOptions faults;
  faults.truncate_snapshot_every = 2;
  for (const bool onvif : {false, true}) {
    auto emulator = StartEmulator(
        *served, onvif ? CameraEmulatorOptions::Protocol::kOnvif : CameraEmulatorOptions::Protocol::kVapix, faults);
    std::unique_ptr<PtzCamera> camera;
    if (onvif) {
      auto c = std::make_unique<OnvifCamera>("127.0.0.1", emulator->port(), "/onvif/device_service", kUser, kPassword,
                                             FastOnvif());
      ASSERT_TRUE(c->Connect().ok());
      camera = std::move(c);
    } else {
      VapixOptions o = FastVapix();
      o.use_stream = false;
      auto c = std::make_unique<VapixCamera>("127.0.0.1", emulator->port(), kUser, kPassword, o);
      ASSERT_TRUE(c->Connect().ok());
      camera = std::move(c);
    }
    int whole = 0, cut = 0;
    for (int k = 0; k < 4; ++k) {  // every 2nd snapshot is cut: two of each
      auto frame = camera->GrabFrame();
      if (frame.ok()) {
        ++whole;
        EXPECT_FALSE(frame->image.empty());
        continue;
      }
      ++cut;
      const std::string& m = frame.error().message;
      EXPECT_EQ(frame.error().code, ErrorCode::kProtocol);
      EXPECT_NE(m.find(onvif ? "onvif://operator@127.0.0.1" : "vapix://operator@127.0.0.1"), std::string::npos) << m;
      EXPECT_NE(m.find("snapshot"), std::string::npos) << m;
      EXPECT_NE(m.find("truncated JPEG"), std::string::npos) << m;
    }
    EXPECT_EQ(whole, 2) << (onvif ? "ONVIF" : "VAPIX");
    EXPECT_EQ(cut, 2) << (onvif ? "ONVIF" : "VAPIX") << ": a truncated JPEG was taken for a frame";
  }
}

TEST(CameraEmulatorTest, NobodyListeningIsATimeoutNamingTheStep) {
  VapixOptions options = FastVapix();
  options.http.max_attempts = 2;
  options.http.connect_timeout_s = 0.5;
  VapixCamera camera("127.0.0.1", 1, kUser, kPassword, options);  // port 1: nothing listens
  const Status connected = camera.Connect();
  ASSERT_FALSE(connected.ok());
  EXPECT_EQ(connected.error().code, ErrorCode::kTimeout);
  EXPECT_NE(connected.error().message.find("query=limits"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow

namespace plantshadow {
namespace {

CameraEmulatorOptions WithPersonality(const char* name) {
  CameraEmulatorOptions o;
  o.behaviour = FindPersonality(name).value().behaviour;
  return o;
}

std::string SoapBodyOf(const std::string& body_xml) {
  return "<?xml version=\"1.0\"?><s:Envelope xmlns:s=\"http://www.w3.org/2003/05/soap-envelope\" "
         "xmlns:tptz=\"http://www.onvif.org/ver20/ptz/wsdl\"><s:Body>" +
         body_xml + "</s:Body></s:Envelope>";
}

// A move the camera refuses, on a camera that sends faults in HTTP 500: one request,
// a typed error with the reason and both subcodes, nothing retried.
TEST(CameraEmulatorPersonality, APersistentFaultIsTypedAfterOneAttempt) {
  auto served = MakeSim();
  auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kOnvif, WithPersonality("axis-onvif"));
  OnvifCamera camera("127.0.0.1", emulator->port(), "/onvif/device_service", kUser, kPassword, FastOnvif());
  ASSERT_TRUE(camera.Connect().ok());
  EXPECT_TRUE(camera.uses_ws_security());
  const long before = emulator->stats().requests;
  const Status refused = camera.MoveAbsolute({0.0, DegToRad(30.0), 100.0}, 1.0);  // above the horizon
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kCamera);
  const std::string& m = refused.error().message;
  EXPECT_NE(m.find("AbsoluteMove: SOAP fault env:Sender / ter:InvalidArgVal / ter:InvalidPosition"),
            std::string::npos) << m;
  EXPECT_NE(m.find("outside the camera's range"), std::string::npos) << m;
  EXPECT_NE(m.find("(HTTP 500)"), std::string::npos) << m;
  EXPECT_EQ(emulator->stats().requests - before, 1) << "the refused move was sent again";
  EXPECT_EQ(emulator->stats().double_credentials, 0);
}

// What real cameras answer where the blocking emulator challenged: an empty POST
// (libcurl's Digest probe) is a fault in 400 or 500; an unknown profile ter:NoProfile.
TEST(CameraEmulatorPersonality, EmptyPostsAndUnknownProfilesAreFaults) {
  auto served = MakeSim();
  for (const auto& [name, status] : {std::pair<const char*, long>{"axis-onvif", 400}, {"strict-onvif", 500}}) {
    auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kOnvif, WithPersonality(name));
    const std::string base = "http://127.0.0.1:" + std::to_string(emulator->port());
    HttpClient http("test", base, "", "", FastOnvif().http);
    auto empty = http.PostSoap("probe", base + "/onvif/ptz_service", "", "application/soap+xml",
                               HttpClient::HttpAuth::kNone);
    ASSERT_TRUE(empty.ok()) << empty.error().ToString();
    EXPECT_EQ(empty->status, status) << name;
    EXPECT_NE(empty->body.find("No SOAP message in the request body"), std::string::npos);
    auto doc = ParseSoapReply(empty->body, "probe");
    EXPECT_FALSE(doc.ok());
  }
  auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kOnvif);
  const std::string base = "http://127.0.0.1:" + std::to_string(emulator->port());
  HttpClient http("test", base, kUser, kPassword, FastOnvif().http);
  auto reply = http.PostSoap("GetStatus", base + "/onvif/ptz_service",
                             SoapBodyOf("<tptz:GetStatus><tptz:ProfileToken>nope</tptz:ProfileToken></tptz:GetStatus>"),
                             "application/soap+xml", HttpClient::HttpAuth::kDigest);
  ASSERT_TRUE(reply.ok());
  auto fault = ParseSoapReply(reply->body, "GetStatus");
  ASSERT_FALSE(fault.ok());
  EXPECT_NE(fault.error().message.find("ter:InvalidArgVal / ter:NoProfile"), std::string::npos)
      << fault.error().message;
}

// A camera that takes only HTTP Digest and answers libcurl's body-less Digest probe
// with 400: libcurl's own CURLAUTH_DIGEST cannot log in; the driver's Digest
// (camera/http/http_digest.h) sends every request with its body, answers the 401 on
// the real request, keeps the nonce (SHA-256, nc counting up) and takes stale=true.
TEST(CameraEmulatorPersonality, ADigestOnlyCameraThatRefusesTheProbeIsDrivenWithDigest) {
  auto served = MakeSim();
  for (const bool advertised : {false, true}) {  // true: says UsernameToken="true" but ignores tokens
    CameraEmulatorOptions options = WithPersonality("digest-onvif");
    options.behaviour.digest_nonce_lifetime_s = 0.1;  // stale several times in this test
    options.behaviour.advertise_username_token = advertised;
    auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kOnvif, options);
    const std::string url = "http://127.0.0.1:" + std::to_string(emulator->port()) + "/onvif/ptz_service";
    if (!advertised) {
      // libcurl's own Digest: the probe goes without the body and is refused.
      CURL* curl = curl_easy_init();
      const std::string body = SoapBodyOf("<tptz:GetNodes/>");
      curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
      curl_easy_setopt(curl, CURLOPT_USERNAME, kUser);
      curl_easy_setopt(curl, CURLOPT_PASSWORD, kPassword);
      curl_easy_setopt(curl, CURLOPT_HTTPAUTH, static_cast<long>(CURLAUTH_DIGEST));
      curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body.c_str());
      curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, +[](char*, std::size_t a, std::size_t b, void*) { return a * b; });
      ASSERT_EQ(curl_easy_perform(curl), CURLE_OK);
      long status = 0;
      curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &status);
      curl_easy_cleanup(curl);
      EXPECT_EQ(status, 400) << "libcurl's Digest probe was not refused: the personality tests nothing";
      EXPECT_EQ(emulator->stats().empty_posts, 1);
    }
    const long empty_before = emulator->stats().empty_posts;
    OnvifCamera camera("127.0.0.1", emulator->port(), "/onvif/device_service", kUser, kPassword, FastOnvif());
    const Status connected = camera.Connect();
    ASSERT_TRUE(connected.ok()) << connected.error().ToString();
    EXPECT_FALSE(camera.uses_ws_security());
    const std::vector<PtzPosition> targets = Targets(TestPlant());
    for (const PtzPosition& target : targets) {
      ASSERT_TRUE(camera.MoveAbsolute(target, 1.0).ok());
      std::this_thread::sleep_for(std::chrono::milliseconds(150));  // the nonce goes stale meanwhile
      ASSERT_TRUE(camera.GrabFrame().ok());  // the snapshot GET with Digest too
      auto at = camera.GetPosition();
      ASSERT_TRUE(at.ok());
      EXPECT_NEAR(at->pan, target.pan, DegToRad(0.01));
    }
    const CameraEmulator::Stats stats = emulator->stats();
    EXPECT_EQ(stats.empty_posts - empty_before, 0) << "a body-less probe reached the camera";
    EXPECT_EQ(stats.double_credentials, 0);
    EXPECT_EQ(stats.digest_replays, 0) << "an nc was sent twice on one nonce";
    EXPECT_GE(stats.stale_nonces, 3) << "the nonce was not kept across requests";
    // One challenge to start (to the first request with credentials, or to the token
    // the camera ignored, kept by the client), then one per stale nonce.
    EXPECT_LE(stats.digest_challenges, stats.stale_nonces + 2);
    std::cout << "digest-onvif (UsernameToken advertised " << advertised << "): " << stats.requests
              << " requests, " << stats.digest_challenges << " challenges, " << stats.stale_nonces
              << " stale\n";
  }
}

// Non-blocking moves: a command during a move wins from where the camera is (the
// pre-move never arrives); a move starts motion_start_delay_s after its command.
// The drivers confirm a pre-move before the next command and wait for the start.
TEST(CameraEmulatorPersonality, NewestCommandWinsAndDriversWaitForTheStart) {
  const Plant plant = TestPlant();
  auto served = MakeSim();
  CameraEmulatorOptions options = WithPersonality("axis-m5525e-vapix");
  options.behaviour.motion_start_delay_s = 10.0;  // 0.2 s at the test's time scale 0.02
  auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kVapix, options);
  const std::string base = "http://127.0.0.1:" + std::to_string(emulator->port());
  HttpClient raw("test", base, kUser, kPassword, FastVapix().http);
  auto before = raw.Get("position", "/axis-cgi/com/ptz.cgi?query=position");
  ASSERT_TRUE(before.ok());
  ASSERT_TRUE(raw.Get("move", "/axis-cgi/com/ptz.cgi?pan=90&tilt=-45&zoom=1").ok());
  auto early = raw.Get("position", "/axis-cgi/com/ptz.cgi?query=position");
  ASSERT_TRUE(early.ok());
  EXPECT_EQ(early->body, before->body) << "moved before its start delay";
  ASSERT_TRUE(raw.Get("move", "/axis-cgi/com/ptz.cgi?pan=-90&tilt=-45&zoom=1").ok());
  EXPECT_EQ(emulator->stats().interrupted_moves, 1);
  auto pan_refused = raw.Get("move", "/axis-cgi/com/ptz.cgi?pan=190&tilt=-45");
  ASSERT_TRUE(pan_refused.ok());
  EXPECT_NE(pan_refused->body.find("Error: pan=190 outside -180..180"), std::string::npos);

  // Let the raw commands' move play out (0.2 s start delay, then ~25 ms of motion).
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  VapixOptions fast = FastVapix();
  fast.motion_start_timeout_s = 2.0;
  VapixCamera camera("127.0.0.1", emulator->port(), kUser, kPassword, fast);
  ASSERT_TRUE(camera.Connect().ok());
  const long interrupted = emulator->stats().interrupted_moves;
  const std::vector<PtzPosition> targets = Targets(plant);
  ASSERT_TRUE(camera.MoveAbsolute({targets[0].pan - 0.02, targets[0].tilt - 0.02, 3000}, 1.0).ok());  // pre-move
  ASSERT_TRUE(camera.MoveAbsolute(targets[0], 0.01).ok());
  ASSERT_TRUE(camera.WaitUntilIdle(30).ok());
  auto frame = camera.GrabFrame();
  ASSERT_TRUE(frame.ok());
  EXPECT_NEAR(frame->position.pan, std::remainder(targets[0].pan, 2 * std::numbers::pi), DegToRad(0.05));
  EXPECT_NEAR(frame->position.tilt, targets[0].tilt, DegToRad(0.05));
  EXPECT_EQ(emulator->stats().interrupted_moves, interrupted) << "the driver cut its own pre-move short";
  EXPECT_GT(camera.last_motion_start_s(), 0.15) << "the start delay was not waited for";
}

// The npm packages, installed once for all test processes into a build folder (the
// test's working directory, or $PLANTSHADOW_NPM_CACHE; testing/npm_test_util.h).
// If npm fails, the tests fail.
const std::string& NpmClientsDir() {
  static const std::string dir = [] {
    const char* cache = std::getenv("PLANTSHADOW_NPM_CACHE");
    const std::string d = cache != nullptr && cache[0] != '\0'
                              ? std::string(cache) + "/onvif-clients"
                              : (std::filesystem::current_path() / "npm-onvif-clients").string();
    const std::string install = npm_test::OnceUnderLock(
        d, "timeout 240 npm install --no-save --no-audit --no-fund --silent --prefix '" + d +
               "' onvif@~0.8.0 node-onvif@~0.1.7 > /dev/null 2>&1");
    PS_CHECK(std::system(install.c_str()) == 0, "npm install of onvif and node-onvif failed into " + d);
    return d;
  }();
  return dir;
}

struct NpmCase {
  const char* personality;
  const char* script;
};

class NpmOnvifClients : public ::testing::TestWithParam<NpmCase> {};

// Each client connects, lists profiles, moves absolutely, reads the status until the
// new position shows, and fetches a JPEG snapshot, against each ONVIF personality.
TEST_P(NpmOnvifClients, ConnectMoveStatusAndSnapshot) {
  const NpmCase c = GetParam();
  const std::string clients = NpmClientsDir();
  auto served = MakeSim();
  CameraEmulatorOptions options;
  options.behaviour = FindPersonality(c.personality).value().behaviour;
  auto emulator = StartEmulator(*served, CameraEmulatorOptions::Protocol::kOnvif, options);
  const std::string dir = std::string(PLANTSHADOW_SOURCE_DIR) + "/tests/node/onvif";
  const std::string run = "cd '" + dir + "' && NODE_PATH='" + clients + "/node_modules' " + kCameraPasswordEnv +
                          "='" + std::string(kPassword) + "' timeout 40 node " + c.script + " " +
                          std::to_string(emulator->port()) + " " + kUser;
  EXPECT_EQ(std::system(run.c_str()), 0) << c.script << " against " << c.personality << " (see its output above)";
  EXPECT_EQ(emulator->stats().moves, 1);
  auto position = served->GetPosition();
  ASSERT_TRUE(position.ok());
  // x = 0.5 over -180..180; y = -0.5 over the personality's tilt range (-90..0, or -90..+20).
  const double tilt_max = options.behaviour.tilt_max_deg.value_or(0.0);
  EXPECT_NEAR(RadToDeg(position->pan), 90.0, 0.006);
  EXPECT_NEAR(RadToDeg(position->tilt), -90.0 + 0.25 * (tilt_max + 90.0), 0.006);
}

INSTANTIATE_TEST_SUITE_P(
    Personalities, NpmOnvifClients,
    ::testing::Values(NpmCase{"blocking", "check_emulator.js"}, NpmCase{"axis-onvif", "check_emulator.js"},
                      NpmCase{"generic-onvif", "check_emulator.js"}, NpmCase{"strict-onvif", "check_emulator.js"},
                      // node-onvif sends SOAP with WS-Security only (no HTTP Digest): it cannot talk to digest-onvif.
                      NpmCase{"digest-onvif", "check_emulator.js"},
                      NpmCase{"blocking", "check_node_onvif.js"}, NpmCase{"axis-onvif", "check_node_onvif.js"},
                      NpmCase{"generic-onvif", "check_node_onvif.js"}, NpmCase{"strict-onvif", "check_node_onvif.js"}),
    [](const auto& param_info) {
      const std::string script = param_info.param.script;
      std::string n = script.substr(6, script.size() - 9) + "_" + param_info.param.personality;
      for (char& ch : n) {
        if (ch == '-' || ch == '.') ch = '_';
      }
      return n;
    });

}  // namespace
}  // namespace plantshadow
