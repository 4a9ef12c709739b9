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

  auto rough = RunRoughScan(ctx, options.rough);
  if (!rough.ok()) return rough.error();
  obs.rough_scan_seconds = rough->seconds;
  for (const auto& [id, hit] : rough->hits) obs.tags.push_back(hit.sighting);

  Result<FineScanResult> fine = options.strategy == ScanStrategy::kPaper
                                    ? PaperFineScan(ctx, rough->hits, options.paper)
                                    : FastFineScan(ctx, rough->hits, options.fast);
  if (!fine.ok()) return fine.error();
  obs.fine_scan_seconds = fine->seconds;
  for (const auto& t : fine->observations) obs.tags.push_back(t);
  std::set<int> unknown = rough->unknown_tags;
  unknown.insert(fine->unknown_tags.begin(), fine->unknown_tags.end());
  obs.unknown_tags.assign(unknown.begin(), unknown.end());
  obs.missing_tags.assign(fine->missing_tags.begin(), fine->missing_tags.end());
  return obs;
}

}  // namespace plantshadow
