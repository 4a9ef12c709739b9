#include "plantshadow/capture/capture.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <set>

#include "plantshadow/export/exporter.h"
#include "plantshadow/survey/plan_svg.h"
#include "plantshadow/survey/report.h"
#include "plantshadow/vision/tag_family.h"

namespace plantshadow {

std::string UtcTimestamp() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

Result<CaptureResult> RunCapture(const Plant& plant, PtzCamera& camera, AprilTagDetector& detector,
                                 const CaptureOptions& options) {
  ScanState state;
  return RunCapture(plant, camera, detector, options, &state, {});
}

AprilTagDetectorOptions DetectorOptionsFor(const Plant& plant, const CameraProfile& profile) {
  AprilTagDetectorOptions options;
  options.families = {plant.markers.family};
  options.error_bits = kFamilyErrorBits;
  options.response = profile.response;
  return options;
}

Result<ScanSetup> PrepareScan(const Plant& plant, const CaptureOptions& options) {
  ScanSetup setup{options.profile.value_or(DefaultCameraProfile()), DefaultScanOptions(options.strategy)};
  PS_RETURN_IF_ERROR(setup.profile.Check());
  setup.scan.angular_sigma = setup.profile.ReadingSigma();
  setup.scan.seed = options.seed.value_or(plant.simulation ? plant.simulation->seed : 0u);
  // The scans' quad sizes were set for tagStandard52h13 (6 cells across the quad):
  // a family with more cells across needs a larger quad for the same pixels per
  // cell to decode (tag36h11: 8 cells, x 4/3; measured: paper-line in tag36h11
  // missed its two farthest marks without this).
  auto layout = GetTagFamilyLayout(plant.markers.family);
  if (!layout.ok()) return layout.error().WithContext("markers.family");
  const double cells = std::max(1.0, layout->width_at_border / 6.0);
  setup.scan.guided_search.min_quad_px *= cells;
  setup.scan.rough.min_quad_px *= cells;
  setup.scan.fast.min_quad_px *= cells;
  setup.scan.fast.target_quad_px *= cells;
  return setup;
}

Result<CaptureResult> RunCapture(const Plant& plant, PtzCamera& camera, AprilTagDetector& detector,
                                 const CaptureOptions& options, ScanState* state,
                                 const ScanCheckpointFn& checkpoint) {
  auto setup = PrepareScan(plant, options);
  if (!setup.ok()) return setup.error();
  ScanContext ctx = setup->Context(camera, detector, plant, options.progress);
  auto observations = RunScan(ctx, setup->scan, state, checkpoint);
  if (!observations.ok()) return observations.error().WithContext("capture with " + camera.Describe());
  auto result = SolveRecorded(plant, *observations, options.method);
  if (!result.ok()) return result.error();
  return result;
}

Result<CaptureResult> SolveRecorded(const Plant& plant, const Observations& observations,
                                    SolveMethod method) {
  SolveOptions solve;
  solve.method = method;
  auto solution = SolveShadow(plant, observations, solve);
  if (!solution.ok()) return solution.error();
  CaptureResult result{observations, *solution, ""};
  result.solution.shadow.captured_at = UtcTimestamp();
  const std::set<int> hidden(observations.hidden_tags.begin(), observations.hidden_tags.end());
  for (int id : observations.missing_tags)
    result.solution.messages.push_back(
        "tag " + std::to_string(id) + " was not found" +
        (hidden.count(id)
             ? " (at the planned layout it is hidden from the camera: see `plantshadow plant check`)"
             : ""));
  for (int id : observations.unknown_tags)
    result.solution.messages.push_back("tag " + std::to_string(id) +
                                       " was seen but is in no list of the plant");
  result.report_json = ReportJson(plant, observations, result.solution.shadow, result.solution.messages);
  return result;
}

Status WriteCaptureOutputs(const std::filesystem::path& dir, const std::string& plant_yaml,
                           const Plant& plant, const CaptureResult& capture,
                           const std::filesystem::path& model_dir) {
  const Shadow& shadow = capture.solution.shadow;
  ExportOptions exports;
  exports.model_dir = model_dir;
  exports.previous_dir = dir;  // stations.lif.json's layoutVersion counts on from the earlier capture
  auto files = RenderExports(plant, shadow, exports);
  if (!files.ok()) return files.error().WithContext("exports");
  files->Add("plant.yaml", plant_yaml);
  files->Add("observations.json", ObservationsToJson(capture.observations));
  files->Add("layout.json", ShadowToJson(shadow));
  files->Add("report.json", capture.report_json);
  files->Add("plan.svg", PlanSvg(plant, shadow));
  return files->Commit(dir);
}

}  // namespace plantshadow
