#include "plantshadow/scan/scan.h"

#include <cmath>

#include "plantshadow/core/units.h"

namespace plantshadow {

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
  if (!(angular_sigma > 0.0)) return MakeError(ErrorCode::kInvalidArgument, "scan: angular_sigma must be > 0");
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
    o.rough.analysis_time_s = o.paper_analysis_time_s;
    o.rough.centre_each_tag = true;
    o.paper.analysis_time_s = o.paper_analysis_time_s;
  }
  return o;
}

Result<Observations> RunScan(ScanContext& ctx, const ScanOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  Observations obs;
  obs.plant_name = ctx.plant.name;
  obs.camera = ctx.camera.Describe();
  obs.strategy = ToString(options.strategy);
  obs.clock = ctx.camera.clock().IsVirtual() ? "virtual" : "wall";
  obs.seed = options.seed;
  obs.axis_correction = ctx.axes;
  obs.angular_sigma = options.angular_sigma;
  obs.pixel_sigma = options.pixel_sigma;

  std::set<int> unknown;
  std::set<int> seen;
  auto add_fine = [&](const FineScanResult& fine) {
    obs.fine_scan_seconds += fine.seconds;
    for (const auto& t : fine.observations) {
      obs.tags.push_back(t);
      seen.insert(t.tag_id);
    }
    unknown.insert(fine.unknown_tags.begin(), fine.unknown_tags.end());
  };
  auto add_rough = [&](const std::map<int, RoughHit>& hits, double seconds) {
    obs.rough_scan_seconds += seconds;
    for (const auto& [id, hit] : hits)
      if (!hit.predicted) obs.tags.push_back(hit.sighting);
  };
  auto fine_scan = [&](const std::map<int, RoughHit>& hits) {
    return options.strategy == ScanStrategy::kPaper ? PaperFineScan(ctx, hits, options.paper)
                                                    : FastFineScan(ctx, hits, options.fast);
  };

  if (options.strategy == ScanStrategy::kFast && options.guided) {
    auto guided = GuidedSearch(ctx, options.guided_search);
    if (!guided.ok()) return guided.error();
    add_rough(guided->hits, guided->seconds);
    unknown.insert(guided->unknown_tags.begin(), guided->unknown_tags.end());
    if (!guided->hits.empty()) {
      auto fine = fine_scan(guided->hits);
      if (!fine.ok()) return fine.error();
      add_fine(*fine);
    }
  }
  std::set<int> missing;
  for (int id : ctx.ExpectedTags())
    if (!seen.count(id)) missing.insert(id);
  if (!missing.empty()) {
    RoughScanOptions rough = options.rough;
    rough.only_tags = missing;
    auto found = RunRoughScan(ctx, rough);
    if (!found.ok()) return found.error();
    add_rough(found->hits, found->seconds);
    unknown.insert(found->unknown_tags.begin(), found->unknown_tags.end());
    if (!found->hits.empty()) {
      auto fine = fine_scan(found->hits);
      if (!fine.ok()) return fine.error();
      add_fine(*fine);
    }
  }
  for (int id : ctx.ExpectedTags())
    if (!seen.count(id)) obs.missing_tags.push_back(id);
  obs.unknown_tags.assign(unknown.begin(), unknown.end());
  return obs;
}

}  // namespace plantshadow
