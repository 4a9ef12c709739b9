#include "plantshadow/capture/resume.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/json_reader.h"
#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

using json = nlohmann::json;

// The rough hit of a recorded rough sighting: the same computation as during the
// scan (HitFromDetection), from the recorded reading, zoom and pixels.
RoughHit HitFromSighting(const ScanContext& ctx, const TagObservation& s) {
  Frame frame;
  frame.timestamp = s.camera_time;
  frame.position = {s.reported.pan, s.reported.tilt, s.zoom};
  TagDetection det;
  det.id = s.tag_id;
  det.family = s.family;
  det.decision_margin = s.decision_margin;
  det.centre = s.centre;
  det.corners = s.corners;
  return HitFromDetection(ctx, frame, det);
}

// Hits ordered by pan angle, cut into chunks of `size`.
std::vector<std::map<int, RoughHit>> ChunksByPan(const std::map<int, RoughHit>& hits, int size) {
  std::vector<const RoughHit*> ordered;
  for (const auto& [id, hit] : hits) ordered.push_back(&hit);
  std::sort(ordered.begin(), ordered.end(), [](const RoughHit* a, const RoughHit* b) {
    const double pa = std::remainder(a->aim.pan, 2 * kPi), pb = std::remainder(b->aim.pan, 2 * kPi);
    return pa != pb ? pa < pb : a->tag_id < b->tag_id;
  });
  std::vector<std::map<int, RoughHit>> chunks;
  for (size_t i = 0; i < ordered.size(); ++i) {
    if (i % static_cast<size_t>(size) == 0) chunks.emplace_back();
    chunks.back().emplace(ordered[i]->tag_id, *ordered[i]);
  }
  return chunks;
}

void Finish(const ScanContext& ctx, Observations* obs) {
  std::set<int> seen;
  for (const TagObservation& t : obs->tags)
    if (t.phase == "fine") seen.insert(t.tag_id);
  obs->missing_tags.clear();
  for (int id : ctx.ExpectedTags())
    if (!seen.count(id)) obs->missing_tags.push_back(id);
}

}  // namespace

Status ResumableCaptureOptions::Check() const {
  if (tags_per_checkpoint < 1)
    return MakeError(ErrorCode::kInvalidArgument, "resumable capture: tags_per_checkpoint must be >= 1");
  return Status::Ok();
}

Result<CaptureResult> RunResumableCapture(const Plant& plant, PtzCamera& camera, AprilTagDetector& detector,
                                          const ResumableCaptureOptions& options, const ResumeState& start,
                                          const CheckpointFn& checkpoint) {
  PS_RETURN_IF_ERROR(options.Check());
  const CaptureOptions& capture = options.capture;
  const CameraProfile profile = capture.profile.value_or(DefaultCameraProfile());
  PS_RETURN_IF_ERROR(profile.Check());
  ScanContext ctx{camera, detector, profile.zoom, profile.ApproachCorrection(), plant, capture.progress};
  ScanOptions scan = DefaultScanOptions(capture.strategy);
  scan.angular_sigma = profile.ReadingSigma();
  scan.seed = capture.seed.value_or(plant.simulation ? plant.simulation->seed : 0u);
  PS_RETURN_IF_ERROR(scan.Check());
  const std::string where = "capture with " + camera.Describe();

  ResumeState state = start;
  Observations& obs = state.observations;
  if (!state.rough_done) {
    obs = Observations{};
    obs.plant_name = plant.name;
    obs.camera = camera.Describe();
    obs.strategy = ToString(scan.strategy);
    obs.clock = camera.clock().IsVirtual() ? "virtual" : "wall";
    obs.seed = scan.seed;
    obs.axis_correction = ctx.axes;
    obs.angular_sigma = scan.angular_sigma;
    obs.pixel_sigma = scan.pixel_sigma;
    state.fine_done_tags.clear();
  } else if (obs.strategy != ToString(scan.strategy)) {
    return MakeError(ErrorCode::kInvalidArgument, where + ": the partial capture used the " + obs.strategy +
                                                      " strategy, not " + ToString(scan.strategy));
  }

  std::map<int, RoughHit> hits;
  std::set<int> unknown(obs.unknown_tags.begin(), obs.unknown_tags.end());
  if (!state.rough_done) {
    auto rough = RunRoughScan(ctx, scan.rough);
    if (!rough.ok()) return rough.error().WithContext(where + ": rough scan");
    obs.rough_scan_seconds = rough->seconds;
    for (const auto& [id, hit] : rough->hits) obs.tags.push_back(hit.sighting);
    unknown.insert(rough->unknown_tags.begin(), rough->unknown_tags.end());
    obs.unknown_tags.assign(unknown.begin(), unknown.end());
    hits = rough->hits;
    state.rough_done = true;
    Finish(ctx, &obs);
    if (checkpoint) PS_RETURN_IF_ERROR(checkpoint(state));
  } else {
    for (const TagObservation& s : obs.tags)
      if (s.phase == "rough") hits[s.tag_id] = HitFromSighting(ctx, s);
  }

  const std::set<int> done(state.fine_done_tags.begin(), state.fine_done_tags.end());
  std::map<int, RoughHit> pending;
  for (const auto& [id, hit] : hits)
    if (!done.count(id)) pending.emplace(id, hit);
  const auto chunks = ChunksByPan(pending, options.tags_per_checkpoint);
  for (size_t c = 0; c < chunks.size(); ++c) {
    Result<FineScanResult> fine = scan.strategy == ScanStrategy::kPaper ? PaperFineScan(ctx, chunks[c], scan.paper)
                                                                         : FastFineScan(ctx, chunks[c], scan.fast);
    if (!fine.ok())
      return fine.error().WithContext(where + ": fine scan (part " + std::to_string(c + 1) + " of " +
                                      std::to_string(chunks.size()) + ")");
    obs.fine_scan_seconds += fine->seconds;
    for (const TagObservation& t : fine->observations) obs.tags.push_back(t);
    unknown.insert(fine->unknown_tags.begin(), fine->unknown_tags.end());
    obs.unknown_tags.assign(unknown.begin(), unknown.end());
    for (const auto& [id, hit] : chunks[c]) state.fine_done_tags.push_back(id);
    Finish(ctx, &obs);
    if (checkpoint) PS_RETURN_IF_ERROR(checkpoint(state));
  }
  Finish(ctx, &obs);
  auto result = SolveRecorded(plant, obs, capture.method);
  if (!result.ok()) return result.error();
  return result;
}

std::string PartialCaptureToJson(const PartialCapture& p) {
  json j;
  j["format"] = "plantshadow-partial-capture";
  j["version"] = 1;
  j["failure"] = p.failure;
  j["plant_source"] = p.plant_source;
  j["plant_yaml"] = p.plant_yaml;
  j["camera_uri"] = p.camera_uri;
  j["strategy"] = p.strategy;
  j["method"] = p.method;
  j["seed"] = p.seed ? json(*p.seed) : json(nullptr);
  j["profile_yaml"] = p.profile_yaml;
  j["rough_done"] = p.state.rough_done;
  j["fine_done_tags"] = p.state.fine_done_tags;
  j["observations"] = json::parse(ObservationsToJson(p.state.observations));
  return j.dump(1) + "\n";
}

Result<PartialCapture> PartialCaptureFromJson(const std::string& text, const std::string& source) {
  auto parsed = JsonReader::Parse(text, source);
  if (!parsed.ok()) return parsed.error();
  const json& j = *parsed;
  JsonReader r(source);
  if (r.String(j, "$", "format") != "plantshadow-partial-capture" && !r.error())
    return MakeError(ErrorCode::kParse, source + ": $.format: expected \"plantshadow-partial-capture\"");
  if (r.Int(j, "$", "version") != 1 && !r.error())
    return MakeError(ErrorCode::kParse, source + ": $.version: expected 1");
  PartialCapture p;
  p.failure = r.String(j, "$", "failure");
  p.plant_source = r.String(j, "$", "plant_source");
  p.plant_yaml = r.String(j, "$", "plant_yaml");
  p.camera_uri = r.String(j, "$", "camera_uri");
  p.strategy = r.String(j, "$", "strategy");
  p.method = r.String(j, "$", "method");
  if (const json* seed = r.Field(j, "$", "seed"); seed && !seed->is_null()) {
    if (!seed->is_number_unsigned()) {
      r.Fail("$.seed", "expected null or a non-negative integer");
    } else {
      p.seed = seed->get<unsigned>();
    }
  }
  p.profile_yaml = r.String(j, "$", "profile_yaml");
  p.state.rough_done = r.Bool(j, "$", "rough_done");
  if (const json* done = r.Array(j, "$", "fine_done_tags")) {
    for (size_t i = 0; i < done->size(); ++i) {
      if (!(*done)[i].is_number_integer()) {
        r.Fail("$.fine_done_tags[" + std::to_string(i) + "]", "expected a tag id (an integer)");
        break;
      }
      p.state.fine_done_tags.push_back((*done)[i].get<int>());
    }
  }
  const json* observations = r.Field(j, "$", "observations");
  if (r.error()) return *r.error();
  auto obs = ObservationsFromJson(observations->dump(), source + ": $.observations");
  if (!obs.ok()) return obs.error();
  p.state.observations = std::move(*obs);
  return p;
}

Status SavePartialCapture(const std::filesystem::path& dir, const PartialCapture& partial) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return MakeError(ErrorCode::kIo, dir.string() + ": cannot create the output folder: " + ec.message());
  return WriteFileAtomically(dir / kPartialCaptureFile, PartialCaptureToJson(partial));
}

Result<PartialCapture> LoadPartialCapture(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / kPartialCaptureFile;
  if (!std::filesystem::exists(path))
    return MakeError(ErrorCode::kNotFound, path.string() + ": no interrupted capture to resume in this folder");
  auto text = ReadFile(path);
  if (!text.ok()) return text.error();
  return PartialCaptureFromJson(*text, path.string());
}

Status RemovePartialCapture(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::remove(dir / kPartialCaptureFile, ec);
  if (ec) return MakeError(ErrorCode::kIo, (dir / kPartialCaptureFile).string() + ": cannot remove: " + ec.message());
  return Status::Ok();
}

}  // namespace plantshadow
