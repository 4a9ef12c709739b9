#include "capture_options.h"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "command.h"
#include "plantshadow/capture/capture.h"
#include "plantshadow/capture/resume.h"
#include "plantshadow/capture/summary.h"

namespace plantshadow::cli {

void CaptureFlags::AddTo(CLI::App& app) {
  app.add_option("--strategy", strategy, "Fine-scan strategy: fast (default) or paper")
      ->check(CLI::IsMember({"fast", "paper"}));
  app.add_option("--method", method, "Solver: adjusted (default) or paper")
      ->check(CLI::IsMember({"adjusted", "paper"}));
  app.add_option("--seed", seed, "Seed of the virtual camera's noise (recorded in the report)");
  app.add_option("--profile", profile,
                 "Camera profile YAML (plantshadow calibrate); default: the paper's calibration");
  app.add_option("--camera", camera,
                 "Camera URI: sim:, vapix://USER@HOST[:PORT], onvif://USER@HOST[:PORT][/PATH]");
  app.add_option("--credentials", credentials,
                 "File with the camera password (mode 0600), if "
                 "PLANTSHADOW_CAMERA_PASSWORD is not set");
  app.add_option("--settle-s", settle_s,
                 "Real cameras: seconds after the camera reports rest before a frame counts (default 0.15)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_flag("--quiet", quiet, "No progress on stderr");
}

int RunCaptureCommand(const Plant& plant, const std::string& plant_yaml,
                      const std::filesystem::path& model_dir, const std::filesystem::path& out,
                      const CaptureFlags& flags) {
  CaptureOptions options;
  options.strategy = *ParseScanStrategy(flags.strategy);
  options.method = *ParseSolveMethod(flags.method);
  options.seed = flags.seed;
  options.camera_uri = flags.camera;
  // What a later `capture --resume` needs (never the password).
  PartialCapture partial;
  partial.plant_yaml = plant_yaml;
  partial.plant_source = plant.source_path;
  partial.camera_uri = flags.camera;
  partial.strategy = flags.strategy;
  partial.method = flags.method;
  partial.seed = flags.seed;
  if (!flags.profile.empty()) {
    auto profile = LoadCameraProfile(flags.profile);
    if (!profile.ok()) return Fail(profile.error().message);
    options.profile = *profile;
    partial.profile_yaml = ToCameraProfileYaml(*profile);
  }
  if (!flags.resume.empty()) {
    // Continue an interrupted capture with its own settings; --camera may name a new address.
    auto loaded = LoadPartialCapture(flags.resume);
    if (!loaded.ok()) return Fail(loaded.error().message);
    partial = std::move(*loaded);
    if (!flags.camera.empty()) partial.camera_uri = flags.camera;
    auto strategy = ParseScanStrategy(partial.strategy);
    if (!strategy.ok()) return Fail(strategy.error().message);
    auto method = ParseSolveMethod(partial.method);
    if (!method.ok()) return Fail(method.error().message);
    options.strategy = *strategy;
    options.method = *method;
    options.seed = partial.seed;
    options.camera_uri = partial.camera_uri;
    options.profile.reset();
    if (!partial.profile_yaml.empty()) {
      auto profile = ParseCameraProfileYaml(partial.profile_yaml, flags.resume + "/" + kPartialCaptureFile);
      if (!profile.ok()) return Fail(profile.error().message);
      options.profile = *profile;
    }
    std::fprintf(stderr, "resuming the capture in %s: %zu tag sightings kept (it stopped with: %s)\n",
                 flags.resume.c_str(), partial.state.observations.tags.size(), partial.failure.c_str());
  }
  if (!flags.quiet) {
    options.progress = [](const ScanProgress& p) {
      std::fprintf(stderr, "\r%-5s scan: %3d of %3d tags, camera time %7.1f s", p.phase.c_str(), p.found,
                   p.expected, p.camera_seconds);
      if (p.seconds_left >= 0) std::fprintf(stderr, ", about %6.1f s left", p.seconds_left);
      std::fprintf(stderr, "   ");
      std::fflush(stderr);
    };
  }
  auto detector = AprilTagDetector::Create({});
  if (!detector.ok()) return Fail(detector.error().message);
  OpenCameraOptions open;
  open.seed = options.seed;
  if (!flags.credentials.empty()) open.credentials_file = flags.credentials;
  if (flags.settle_s) open.vapix.settle_delay_s = open.onvif.settle_delay_s = *flags.settle_s;
  const std::string kept =
      " (nothing in " + out.string() + " was changed" +
      (flags.resume.empty() ? std::string(")") : "; the interrupted capture is kept for --resume)");
  auto camera = OpenCamera(plant, options.camera_uri, open);
  if (!camera.ok()) return Fail(camera.error().message + kept);
  // After every stage of the scan, and every fine view at most once a second of
  // wall time: what was measured so far (the state itself is partial.state).
  auto last_save = std::chrono::steady_clock::now() - std::chrono::hours(1);
  ScanStage last_stage = partial.state.stage;
  auto checkpoint = [&](const ScanState& state) {
    const auto now = std::chrono::steady_clock::now();
    if (state.stage == last_stage && now - last_save < std::chrono::seconds(1)) return Status::Ok();
    last_save = now;
    last_stage = state.stage;
    partial.failure.clear();
    return SavePartialCapture(out, partial);
  };
  auto capture = RunCapture(plant, **camera, *detector, options, &partial.state, checkpoint);
  if (!flags.quiet) std::fprintf(stderr, "\n");
  if (!capture.ok()) {
    std::string message = capture.error().message;
    if (partial.state.stage != ScanStage::kSearch) {
      partial.failure = message;
      const Status saved = SavePartialCapture(out, partial);
      const std::string file = (out / kPartialCaptureFile).string();
      message += saved.ok() ? "; the " + std::to_string(partial.state.observations.tags.size()) +
                                  " tag sightings measured so far are kept in " + file +
                                  ": continue with `plantshadow capture --resume " + out.string() + "`"
                            : "; saving what was measured failed: " + saved.error().message;
      return Fail(message + " (the earlier shadow in " + out.string() + " was not changed)");
    }
    return Fail(message + kept);
  }
  const Status written = WriteCaptureOutputs(out, plant_yaml, plant, *capture, model_dir);
  if (!written.ok()) return Fail(written.error().message);
  const Status removed = RemovePartialCapture(out);
  if (!removed.ok()) return Fail(removed.error().message);
  std::cout << CaptureSummary(plant, *capture) << "\nwritten to " << out.string() << "/\n";
  return 0;
}

}  // namespace plantshadow::cli
