// RunScan: a whole scan — rough, then fine — with one of two strategies.
//
//   fast  (default): the guided search (guided_search.h: landmarks first, the
//          camera pose, then every expected mark's predicted direction), the fine
//          scan of all of them, then — only for tags still missing — the rough
//          scan with a zoom per ring and a fine scan of what it found.
//   paper: Hermann et al. 2023, section 4.3 — the rough scan at zoom 2222 with
//          a pan sweep by the field of view and tilt rows, centring each tag it
//          finds, then PaperFineScan (step by 0.01 deg at 1 % speed until centred).
//          Its per-frame image analysis time and the zoom of its fine scan are
//          not in the paper; the defaults below are stated in docs/scan.md.
//
// Both approach every tag from below in pan and tilt, so the observations are
// corrected with the camera profile's axis correction plus half the backlash of
// each axis (the axis lags behind a move toward increasing angles by half its
// backlash; camera/sim/mechanics.h, the paper's section 4.1).
#pragma once

#include <string>

#include "plantshadow/core/error.h"
#include "plantshadow/scan/fine_scan.h"
#include "plantshadow/scan/guided_search.h"
#include "plantshadow/scan/observations.h"
#include "plantshadow/scan/rough_scan.h"
#include "plantshadow/scan/scan_context.h"

namespace plantshadow {

enum class ScanStrategy { kFast, kPaper };
const char* ToString(ScanStrategy strategy);
Result<ScanStrategy> ParseScanStrategy(const std::string& name);

struct ScanOptions {
  ScanStrategy strategy = ScanStrategy::kFast;
  bool guided = true;  // fast strategy only
  GuidedSearchOptions guided_search;
  RoughScanOptions rough;
  FastFineScanOptions fast;
  PaperFineScanOptions paper;
  // The paper's computer: image analysis per frame (charged to a virtual clock).
  double paper_analysis_time_s = 0.5;
  double paper_rough_zoom = 2222.0;
  // Angular σ of one fine observation (radians) and corner σ (pixels), recorded
  // for the solve: from the camera profile's repeatability at the approach speed.
  double angular_sigma = 0.0;
  double pixel_sigma = 0.15;
  unsigned seed = 0;  // the virtual camera's seed, recorded
  Status Check() const;
};

// The options of the named strategy (paper: fixed zoom, analysis time, centring).
ScanOptions DefaultScanOptions(ScanStrategy strategy);

Result<Observations> RunScan(ScanContext& ctx, const ScanOptions& options);

}  // namespace plantshadow
