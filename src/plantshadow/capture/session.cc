#include "plantshadow/capture/session.h"

#include <chrono>

#include "plantshadow/camera/factory/camera_factory.h"
#include "plantshadow/capture/history_record.h"
#include "plantshadow/plant/cameras.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scene_check.h"

namespace plantshadow {
namespace {

// The interrupted capture's settings replace the new ones: a resumed capture
// goes on as it began (a new camera address is the only thing it may change).
Status AdoptPartialCapture(const PartialCapture& partial, const std::filesystem::path& dir,
                           SessionOptions* options) {
  auto strategy = ParseScanStrategy(partial.strategy);
  if (!strategy.ok()) return strategy.error();
  auto method = ParseSolveMethod(partial.method);
  if (!method.ok()) return method.error();
  options->capture.strategy = *strategy;
  options->capture.method = *method;
  options->capture.seed = partial.seed;
  options->camera.open.seed = partial.seed;
  if (options->camera.uri.empty()) options->camera.uri = partial.camera_uri;
  options->capture.profile.reset();
  if (!partial.profile_yaml.empty()) {
    auto profile = ParseCameraProfileYaml(partial.profile_yaml, (dir / kPartialCaptureFile).string());
    if (!profile.ok()) return profile.error();
    options->capture.profile = *profile;
  }
  return Status::Ok();
}

// What a later `capture --resume` needs to go on (never the password).
PartialCapture NewPartialCapture(const Plant& plant, const SessionOptions& options) {
  PartialCapture partial;
  partial.plant_yaml = options.plant_yaml;
  partial.plant_source = plant.source_path;
  partial.camera_uri = options.camera.uri;
  partial.strategy = ToString(options.capture.strategy);
  partial.method = ToString(options.capture.method);
  partial.seed = options.capture.seed;
  if (options.capture.profile) partial.profile_yaml = ToCameraProfileYaml(*options.capture.profile);
  return partial;
}

}  // namespace

Result<CaptureSession> CaptureSession::Open(const Plant& plant, SessionOptions options) {
  PS_RETURN_IF_ERROR(options.camera.open.Check());
  if (options.out_dir.empty() && options.history_db.empty())
    return MakeError(ErrorCode::kInvalidArgument, "capture: neither an output folder nor a history to write to");
  if (HasCameraList(plant)) {
    // Capturing only the first camera would pass for the whole plant.
    std::string ids;
    for (const std::string& id : CameraIds(plant)) ids += (ids.empty() ? "" : ", ") + id;
    return MakeError(ErrorCode::kInvalidArgument,
                     plant.source_path + ": the plant has a cameras: list (" + ids +
                         "); a capture session takes one camera: open it on PlantForCamera(plant, id) "
                         "(the capture of several cameras is not built yet, docs/multi-camera.md)");
  }
  if (!options.camera.open.seed) options.camera.open.seed = options.capture.seed;
  PartialCapture partial = NewPartialCapture(plant, options);
  return CaptureSession(plant, std::move(options), std::move(partial), false);
}

Result<CaptureSession> CaptureSession::Resume(const std::filesystem::path& dir, SessionOptions options) {
  PS_RETURN_IF_ERROR(options.camera.open.Check());
  auto partial = LoadPartialCapture(dir);
  if (!partial.ok()) return partial.error();
  auto plant = ParsePlantYaml(partial->plant_yaml, partial->plant_source);
  if (!plant.ok()) return plant.error();
  plant->source_path = partial->plant_source;
  PS_RETURN_IF_ERROR(ValidateScene(*plant));
  PS_RETURN_IF_ERROR(AdoptPartialCapture(*partial, dir, &options));
  options.plant_yaml = partial->plant_yaml;
  options.model_dir = std::filesystem::path(partial->plant_source).parent_path();
  options.out_dir = dir;
  partial->camera_uri = options.camera.uri;
  return CaptureSession(std::move(*plant), std::move(options), std::move(*partial), true);
}

Error CaptureSession::NothingChanged(const Error& error) const {
  if (options_.out_dir.empty()) return error;
  Error e = error;
  e.message += " (nothing in " + options_.out_dir.string() + " was changed" +
               (!resumed_ ? std::string(")") : "; the interrupted capture is kept for --resume)");
  return e;
}

Error CaptureSession::Failed(const Error& error) {
  if (options_.out_dir.empty()) return error;  // nowhere to keep sightings
  if (partial_.state.stage == ScanStage::kSearch) return NothingChanged(error);
  const std::string out = options_.out_dir.string();
  Error e = error;
  partial_.failure = error.message;
  const Status saved = SavePartialCapture(options_.out_dir, partial_);
  const std::string file = (options_.out_dir / kPartialCaptureFile).string();
  e.message += saved.ok() ? "; the " + std::to_string(partial_.state.observations.tags.size()) +
                                " tag sightings measured so far are kept in " + file +
                                ": continue with `plantshadow capture --resume " + out + "`"
                          : "; saving what was measured failed: " + saved.error().message;
  e.message += " (the earlier shadow in " + out + " was not changed)";
  return e;
}

Result<CaptureResult> CaptureSession::Scan(AprilTagDetector& detector) {
  // The profile's measured motion-start latency sets the drivers' wait for a move to begin.
  CameraRequest camera_request = options_.camera;
  if (options_.capture.profile) UseCameraProfile(*options_.capture.profile, &camera_request.open);
  auto source = MakeCameraSource(plant_, camera_request);
  if (!source.ok()) return NothingChanged(source.error());
  auto camera = (*source)(0, 0.0);
  if (!camera.ok()) return NothingChanged(camera.error());
  // After every stage of the scan, and every fine view at most once a second of
  // wall time: what was measured so far (the state itself is partial_.state).
  auto last_save = std::chrono::steady_clock::now() - std::chrono::hours(1);
  ScanStage last_stage = partial_.state.stage;
  auto checkpoint = [&](const ScanState& state) {
    if (options_.out_dir.empty()) return Status::Ok();
    const auto now = std::chrono::steady_clock::now();
    if (state.stage == last_stage && now - last_save < std::chrono::seconds(1)) return Status::Ok();
    last_save = now;
    last_stage = state.stage;
    partial_.failure.clear();
    return SavePartialCapture(options_.out_dir, partial_);
  };
  auto capture = RunCapture(plant_, **camera, detector, options_.capture, &partial_.state, checkpoint);
  if (!capture.ok()) return Failed(capture.error());
  return capture;
}

Result<std::optional<RecordedCapture>> CaptureSession::Write(const CaptureResult& capture) {
  if (!options_.out_dir.empty()) {
    PS_RETURN_IF_ERROR(
        WriteCaptureOutputs(options_.out_dir, options_.plant_yaml, plant_, capture, options_.model_dir));
    PS_RETURN_IF_ERROR(RemovePartialCapture(options_.out_dir));
  }
  if (options_.history_db.empty()) return std::optional<RecordedCapture>();
  auto recorded = Record(capture);
  if (!recorded.ok()) {
    const std::string written =
        options_.out_dir.empty() ? "the capture" : "the capture was written to " + options_.out_dir.string() + " but";
    return recorded.error().WithContext(written + " not recorded in the history " + options_.history_db.string());
  }
  return std::optional<RecordedCapture>(std::move(*recorded));
}

Result<RecordedCapture> CaptureSession::Record(const CaptureResult& capture) const {
  auto db = HistoryDb::Open(options_.history_db, HistoryDb::Mode::kReadWrite);
  if (!db.ok()) return db.error();
  auto baseline = db->LatestOfPlant(plant_.name);
  if (!baseline.ok()) return baseline.error();
  const Shadow& shadow = capture.solution.shadow;
  auto changes = ChangesSince(*baseline, shadow);
  if (!changes.ok()) return changes.error();
  HistoryEntry entry{CaptureKind::kFull, options_.plant_yaml, std::move(*changes), options_.out_dir};
  return RecordCapture(*db, capture, shadow, std::move(entry));
}

Result<CaptureResult> CaptureSession::Run(AprilTagDetector& detector) {
  auto capture = Scan(detector);
  if (!capture.ok()) return capture.error();
  auto written = Write(*capture);
  if (!written.ok()) return written.error();
  return capture;
}

}  // namespace plantshadow
