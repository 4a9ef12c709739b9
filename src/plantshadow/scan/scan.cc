#include "plantshadow/scan/scan.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "plantshadow/core/log.h"
#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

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

// Missing: the plant's tags without a fine observation; hidden: those of them
// the plan says the camera cannot see.
void UpdateMissingTags(const ScanContext& ctx, Observations* obs) {
  const std::set<int> seen = obs->FineTagIds();
  obs->missing_tags.clear();
  for (int id : ctx.ExpectedTags())
    if (!seen.count(id)) obs->missing_tags.push_back(id);
  // A hidden mark that another view caught after all is not hidden.
  std::erase_if(obs->hidden_tags, [&](int id) { return seen.count(id) > 0; });
}

}  // namespace

const char* ToString(ScanStrategy strategy) { return strategy == ScanStrategy::kPaper ? "paper" : "fast"; }

Result<ScanStrategy> ParseScanStrategy(const std::string& name) {
  if (name == "fast") return ScanStrategy::kFast;
  if (name == "paper") return ScanStrategy::kPaper;
  return MakeError(ErrorCode::kInvalidArgument, "strategy \"" + name + "\": expected fast or paper");
}

Status ScanOptions::Check() const {
  PS_RETURN_IF_ERROR(rough.Check());
  PS_RETURN_IF_ERROR(fast.Check());
  PS_RETURN_IF_ERROR(paper.Check());
  if (!(angular_sigma > 0.0))
    return MakeError(ErrorCode::kInvalidArgument, "scan: angular_sigma must be > 0");
  if (!(pixel_sigma >= 0.0)) return MakeError(ErrorCode::kInvalidArgument, "scan: pixel_sigma must be >= 0");
  return Status::Ok();
}

ScanOptions DefaultScanOptions(ScanStrategy strategy) {
  ScanOptions o;
  o.strategy = strategy;
  // 1 % speed: range 0.02 deg uniform (sigma = range / sqrt(12)) plus the 0.01 deg
  // readout quantisation (sigma = 0.01 / sqrt(12)).
  o.angular_sigma = DegToRad(std::sqrt(0.02 * 0.02 + 0.01 * 0.01) / std::sqrt(12.0));
  if (strategy == ScanStrategy::kPaper) {
    o.rough.fixed_zoom = o.paper_rough_zoom;
    o.rough.analysis_time_s = o.paper_rough_analysis_time_s;
    o.rough.centre_each_tag = true;
    o.rough.pattern = RoughPattern::kPaperRows;
    o.rough.quad_decimate = 1.0;  // full-resolution detection, as the paper's system reads its frames
    o.paper.analysis_time_s = o.paper_analysis_time_s;
  }
  return o;
}

const char* ToString(ScanStage stage) {
  switch (stage) {
    case ScanStage::kSearch:
      return "search";
    case ScanStage::kFine:
      return "fine";
    case ScanStage::kMissingSearch:
      return "missing-search";
    case ScanStage::kMissingFine:
      return "missing-fine";
    case ScanStage::kDone:
      return "done";
  }
  return "";
}

Result<ScanStage> ParseScanStage(const std::string& name) {
  for (ScanStage stage : {ScanStage::kSearch, ScanStage::kFine, ScanStage::kMissingSearch,
                          ScanStage::kMissingFine, ScanStage::kDone})
    if (name == ToString(stage)) return stage;
  return MakeError(
      ErrorCode::kInvalidArgument,
      "scan stage \"" + name + "\": expected search, fine, missing-search, missing-fine or done");
}

Result<Observations> RunScan(ScanContext& ctx, const ScanOptions& options) {
  ScanState state;
  return RunScan(ctx, options, &state, {});
}

Result<Observations> RunScan(ScanContext& ctx, const ScanOptions& options, ScanState* state,
                             const ScanCheckpointFn& checkpoint) {
  PS_RETURN_IF_ERROR(options.Check());
  Observations& obs = state->observations;
  if (state->stage == ScanStage::kSearch) {
    *state = ScanState{};
    obs.plant_name = ctx.plant.name;
    obs.camera = ctx.camera.Describe();
    obs.strategy = ToString(options.strategy);
    obs.clock = ctx.camera.clock().IsVirtual() ? "virtual" : "wall";
    obs.seed = options.seed;
    obs.axis_correction = ctx.axes;
    obs.angular_sigma = options.angular_sigma;
    obs.pixel_sigma = options.pixel_sigma;
  } else if (obs.strategy != ToString(options.strategy)) {
    return MakeError(ErrorCode::kInvalidArgument, "the scan to continue used the " + obs.strategy +
                                                      " strategy, not " + ToString(options.strategy));
  }
  const bool guided = options.strategy == ScanStrategy::kFast && options.guided;
  std::set<int> unknown(obs.unknown_tags.begin(), obs.unknown_tags.end());

  auto save = [&]() -> Status {
    UpdateMissingTags(ctx, &obs);
    obs.unknown_tags.assign(unknown.begin(), unknown.end());
    return checkpoint ? checkpoint(*state) : Status::Ok();
  };
  auto advance = [&](ScanStage next) {
    state->stage = next;
    state->fine_done_tags.clear();
    return save();
  };
  auto record_rough = [&](const std::map<int, RoughHit>& hits, double seconds, std::vector<int>* found) {
    obs.rough_scan_seconds += seconds;
    for (const auto& [id, hit] : hits) {
      obs.tags.push_back(hit.sighting);
      if (found) found->push_back(id);
    }
  };
  // The fine scan of the hits not yet done, saving after every view.
  auto fine_scan = [&](const std::map<int, RoughHit>& hits) -> Status {
    std::set<int> done(state->fine_done_tags.begin(), state->fine_done_tags.end());
    std::map<int, RoughHit> pending;
    for (const auto& [id, hit] : hits)
      if (!done.count(id)) pending.emplace(id, hit);
    if (pending.empty()) return Status::Ok();
    const double base = obs.fine_scan_seconds;
    const double start = ctx.camera.clock().Now();
    auto after_view = [&](const std::vector<TagObservation>& observed, const std::vector<int>& view_tags) {
      obs.tags.insert(obs.tags.end(), observed.begin(), observed.end());
      for (int id : view_tags)
        if (done.insert(id).second) state->fine_done_tags.push_back(id);
      obs.fine_scan_seconds = base + (ctx.camera.clock().Now() - start);
      return save();
    };
    auto fine = options.strategy == ScanStrategy::kPaper
                    ? PaperFineScan(ctx, pending, options.paper, after_view)
                    : FastFineScan(ctx, pending, options.fast, after_view);
    if (!fine.ok()) return fine.error();
    obs.fine_scan_seconds = base + fine->seconds;
    unknown.insert(fine->unknown_tags.begin(), fine->unknown_tags.end());
    return Status::Ok();
  };

  if (state->stage == ScanStage::kSearch) {
    if (guided) {
      auto search = GuidedSearch(ctx, options.guided_search);
      if (!search.ok()) return search.error().WithContext("guided search");
      record_rough(search->hits, search->seconds, nullptr);
      unknown.insert(search->unknown_tags.begin(), search->unknown_tags.end());
    }
    PS_RETURN_IF_ERROR(advance(ScanStage::kFine));
  }
  if (state->stage == ScanStage::kFine) {
    // The guided search's landmark sightings and, from them, the predicted marks.
    std::map<int, RoughHit> hits;
    for (const TagObservation& s : obs.tags)
      if (s.phase == "rough") hits[s.tag_id] = HitFromSighting(ctx, s);
    if (guided) {
      if (auto prediction = PredictMarks(ctx, hits, options.guided_search)) {
        for (const auto& [id, hit] : prediction->hits) hits.emplace(id, hit);
        obs.hidden_tags.clear();
        for (const auto& [id, why] : prediction->hidden) {
          obs.hidden_tags.push_back(id);
          if (state->fine_done_tags.empty())
            LogInfo("tag " + std::to_string(id) + ": " + why + " at the planned layout");
        }
      }
    }
    if (Status fine = fine_scan(hits); !fine.ok()) return fine.error().WithContext("fine scan");
    PS_RETURN_IF_ERROR(advance(ScanStage::kMissingSearch));
  }
  if (state->stage == ScanStage::kMissingSearch) {
    UpdateMissingTags(ctx, &obs);
    std::set<int> missing(obs.missing_tags.begin(), obs.missing_tags.end());
    // Tags the plan says the camera cannot see are no reason to scan the whole
    // hall; if any other tag is missing, the scan looks for all of them (a
    // facility that moved may have come out of the shadow).
    const std::set<int> hidden(obs.hidden_tags.begin(), obs.hidden_tags.end());
    const bool worth_searching =
        std::any_of(missing.begin(), missing.end(), [&](int id) { return !hidden.count(id); });
    if (worth_searching) {
      RoughScanOptions rough = options.rough;
      rough.only_tags = missing;
      auto found = RunRoughScan(ctx, rough);
      if (!found.ok()) return found.error();  // named "rough scan" by RunRoughScan
      record_rough(found->hits, found->seconds, &state->search_tags);
      unknown.insert(found->unknown_tags.begin(), found->unknown_tags.end());
    }
    PS_RETURN_IF_ERROR(advance(ScanStage::kMissingFine));
  }
  if (state->stage == ScanStage::kMissingFine) {
    // The rough scan's sightings (the last one per tag: it is the one it kept).
    const std::set<int> found(state->search_tags.begin(), state->search_tags.end());
    std::map<int, RoughHit> hits;
    for (const TagObservation& s : obs.tags)
      if (s.phase == "rough" && found.count(s.tag_id)) hits[s.tag_id] = HitFromSighting(ctx, s);
    if (Status fine = fine_scan(hits); !fine.ok())
      return fine.error().WithContext("fine scan of what the rough scan found");
    PS_RETURN_IF_ERROR(advance(ScanStage::kDone));
  }
  UpdateMissingTags(ctx, &obs);
  obs.unknown_tags.assign(unknown.begin(), unknown.end());
  return obs;
}

}  // namespace plantshadow
