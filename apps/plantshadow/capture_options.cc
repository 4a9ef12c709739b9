#include "capture_options.h"

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "command.h"
#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/capture/session.h"
#include "plantshadow/capture/summary.h"
#include "plantshadow/core/log.h"

namespace plantshadow::cli {

void CameraFlags::AddTo(CLI::App& app) {
  app.add_option("--camera", camera,
                 "Camera URI: sim:, vapix://USER@HOST[:PORT], onvif://USER@HOST[:PORT][/PATH] "
                 "(default: the plant file's)");
  app.add_option("--credentials", credentials,
                 std::string("File with the camera password (mode 0600), if ") + kCameraPasswordEnv + " is not set");
  app.add_option("--settle-s", settle_s,
                 "Real cameras: seconds after the camera reports rest before a frame counts (default 0.15)")
      ->check(CLI::Range(0.0, 10.0));
}

CameraRequest CameraFlags::ToRequest() const {
  CameraRequest request;
  request.uri = camera;
  if (!credentials.empty()) request.open.credentials_file = credentials;
  if (settle_s) request.open.vapix.settle_delay_s = request.open.onvif.settle_delay_s = *settle_s;
  return request;
}

void CaptureFlags::AddTo(CLI::App& app) {
  app.add_option("--strategy", strategy, "Fine-scan strategy: fast or paper")
      ->check(CLI::IsMember({"fast", "paper"}))
      ->capture_default_str();
  app.add_option("--method", method, "Solver: adjusted or paper")
      ->check(CLI::IsMember({"adjusted", "paper"}))
      ->capture_default_str();
  app.add_option("--seed", seed, "Seed of the virtual camera's noise (default: the plant file's; in the report)");
  app.add_option("--profile", profile,
                 "Camera profile YAML (plantshadow calibrate); default: the paper's calibration");
  camera.AddTo(app);
  app.add_option("--db", db, "Record the capture in this history database (plantshadow serve --db FILE)");
}

namespace {

Result<SessionOptions> SessionOptionsFrom(const CaptureFlags& flags) {
  SessionOptions options;
  auto strategy = ParseScanStrategy(flags.strategy);
  if (!strategy.ok()) return strategy.error();
  auto method = ParseSolveMethod(flags.method);
  if (!method.ok()) return method.error();
  options.capture.strategy = *strategy;
  options.capture.method = *method;
  options.capture.seed = flags.seed;
  if (!flags.profile.empty()) {
    auto profile = LoadCameraProfile(flags.profile);
    if (!profile.ok()) return profile.error();
    options.capture.profile = *profile;
  }
  options.camera = flags.camera.ToRequest();
  options.history_db = flags.db;
  // One line per phase and every few seconds (a terminal: one line rewritten);
  // nothing with -q/--quiet (core/log.h Progress).
  auto phase = std::make_shared<std::optional<ScanPhase>>();
  options.capture.progress = [phase](const ScanProgress& p) {
    char line[160];
    int n = std::snprintf(line, sizeof line, "%-5s scan: %3d of %3d tags, camera time %7.1f s", ToString(p.phase),
                          p.found, p.expected, p.camera_seconds);
    if (p.seconds_left > 0 && n > 0 && static_cast<size_t>(n) < sizeof line)
      std::snprintf(line + n, sizeof line - static_cast<size_t>(n), ", about %6.1f s left", p.seconds_left);
    const bool new_phase = *phase != p.phase;
    *phase = p.phase;
    Progress(line, new_phase || p.seconds_left == 0.0);
  };
  return options;
}

// Scans, writes and prints the summary: the part of a capture after its session is open.
int RunSession(CaptureSession& session, const CaptureFlags& flags) {
  // The plant's tag family, the profile's camera response.
  auto detector = AprilTagDetector::Create(DetectorOptionsFor(
      session.plant(), session.options().capture.profile.value_or(DefaultCameraProfile())));
  if (!detector.ok()) return Fail(detector.error().message);
  auto capture = session.Scan(*detector);
  EndProgress();
  if (!capture.ok()) return Fail(capture.error().message);
  auto written = session.Write(*capture);
  if (!written.ok()) return Fail(written.error().message);
  std::cout << CaptureSummary(session.plant(), *capture) << "\nwritten to " << session.options().out_dir.string()
            << "/\n";
  if (*written)
    std::cout << "recorded in the history " << flags.db << " as capture #" << (*written)->capture_id << "\n";
  return 0;
}

}  // namespace

int RunCaptureCommand(const Plant& plant, const std::string& plant_yaml,
                      const std::filesystem::path& model_dir, const std::filesystem::path& out,
                      const CaptureFlags& flags) {
  auto options = SessionOptionsFrom(flags);
  if (!options.ok()) return Fail(options.error().message);
  options->plant_yaml = plant_yaml;
  options->model_dir = model_dir;
  options->out_dir = out;
  auto session = CaptureSession::Open(plant, std::move(*options));
  if (!session.ok()) return Fail(session.error().message);
  return RunSession(*session, flags);
}

int ResumeCaptureCommand(const std::filesystem::path& dir, const CaptureFlags& flags) {
  auto options = SessionOptionsFrom(flags);
  if (!options.ok()) return Fail(options.error().message);
  auto session = CaptureSession::Resume(dir, std::move(*options));
  if (!session.ok()) return Fail(session.error().message);
  std::fprintf(stderr, "resuming the capture in %s: %zu tag sightings kept (it stopped with: %s)\n",
               dir.c_str(), session->partial().state.observations.tags.size(), session->partial().failure.c_str());
  return RunSession(*session, flags);
}

}  // namespace plantshadow::cli
