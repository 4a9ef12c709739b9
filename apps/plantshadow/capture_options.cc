#include "capture_options.h"

#include <cstdio>
#include <iostream>

#include "command.h"
#include "plantshadow/capture/capture.h"
#include "plantshadow/capture/summary.h"

namespace plantshadow::cli {

void CaptureFlags::AddTo(CLI::App& app) {
  app.add_option("--strategy", strategy, "Fine-scan strategy: fast (default) or paper")->check(CLI::IsMember({"fast", "paper"}));
  app.add_option("--method", method, "Solver: adjusted (default) or paper")->check(CLI::IsMember({"adjusted", "paper"}));
  app.add_option("--seed", seed, "Seed of the virtual camera's noise (recorded in the report)");
  app.add_option("--profile", profile, "Camera profile YAML (plantshadow calibrate); default: the paper's calibration");
  app.add_option("--camera", camera, "Camera URI: sim:, vapix://USER@HOST[:PORT], onvif://USER@HOST[:PORT][/PATH]");
  app.add_flag("--quiet", quiet, "No progress on stderr");
}

int RunCaptureCommand(const Plant& plant, const std::string& plant_yaml, const std::filesystem::path& out,
                      const CaptureFlags& flags) {
  CaptureOptions options;
  options.strategy = *ParseScanStrategy(flags.strategy);
  options.method = *ParseSolveMethod(flags.method);
  options.seed = flags.seed;
  options.camera_uri = flags.camera;
  if (!flags.profile.empty()) {
    auto profile = LoadCameraProfile(flags.profile);
    if (!profile.ok()) return Fail(profile.error().message);
    options.profile = *profile;
  }
  if (!flags.quiet) {
    options.progress = [](const ScanProgress& p) {
      std::fprintf(stderr, "\r%-5s scan: %3d of %3d tags, camera time %7.1f s", p.phase.c_str(), p.found, p.expected,
                   p.camera_seconds);
      if (p.seconds_left >= 0) std::fprintf(stderr, ", about %6.1f s left", p.seconds_left);
      std::fprintf(stderr, "   ");
      std::fflush(stderr);
    };
  }
  auto detector = AprilTagDetector::Create({});
  if (!detector.ok()) return Fail(detector.error().message);
  auto camera = OpenCamera(plant, flags.camera, flags.seed);
  if (!camera.ok()) return Fail(camera.error().message);
  auto capture = RunCapture(plant, **camera, *detector, options);
  if (!flags.quiet) std::fprintf(stderr, "\n");
  if (!capture.ok()) return Fail(capture.error().message + " (nothing in " + out.string() + " was changed)");
  const Status written = WriteCaptureOutputs(out, plant_yaml, plant, *capture);
  if (!written.ok()) return Fail(written.error().message);
  std::cout << CaptureSummary(plant, *capture) << "\nwritten to " << out.string() << "/\n";
  return 0;
}

}  // namespace plantshadow::cli
