// Guided search: use what the plant file already knows to skip most of the
// rough scan — the landmarks' surveyed positions, the camera's approximate
// position and the facilities' expected (planned or last known) poses.
//
//   1. Landmark directions from the approximate camera position: polar angle
//      theta_i = atan2(r_i, z_c - z_i), plant azimuth alpha_i = atan2(dy, dx).
//      The camera's yaw is unknown, so one ring at the polar angle of the
//      cheapest landmark is swept until any landmark is seen; for a ceiling
//      camera (C's z down, plant_from_camera ~ Rz(gamma) Rx(pi)) its pan is
//      pan_i = gamma - alpha_i, which gives gamma.
//   2. Every other landmark is looked for at its predicted direction (then in a
//      3 x 3 neighbourhood of views if it is not there).
//   3. (PredictMarks) With three or more landmarks the camera pose is solved
//      from these rough sightings (adjusted resection), and every facility with
//      an expected pose gets a predicted aim: the expected mark position seen
//      from that pose.
// GuidedSearch does steps 1 and 2; RunScan (scan.h) calls PredictMarks on the
// recorded sightings, so a fresh and a resumed scan aim alike. Tags it could
// not predict, or that the fine scan does not find where predicted, are left to
// the rough scan. Without an approximate camera position, GuidedSearch returns
// no sightings and the caller scans blind.
#pragma once

#include <map>
#include <optional>
#include <set>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/rigid3.h"
#include "plantshadow/scan/rough_scan.h"
#include "plantshadow/scan/scan_context.h"

namespace plantshadow {

struct GuidedSearchOptions {
  double min_quad_px = 20.0;  // landmark views: the quad must span this
  double overlap = 0.2;       // of the ring sweep's views
  double speed = 1.0;
  int min_landmarks = 3;
  Status Check() const;
};

struct GuidedSearchResult {
  std::map<int, RoughHit> hits;  // landmarks seen, with their sightings
  std::set<int> unknown_tags;
  int views = 0;
  double seconds = 0.0;
};

Result<GuidedSearchResult> GuidedSearch(ScanContext& ctx, const GuidedSearchOptions& options);

// Step 3: the rough camera pose from landmark sightings (hits keyed by tag
// id; predicted hits and tags that are not landmarks are ignored) and every
// expected mark's predicted aim, except for marks hidden at the planned layout.
// Deterministic in its input, so a resumed scan
// (scan.h, ScanState) gets the same aims from the recorded sightings. nullopt
// with fewer than `min_landmarks` sightings or when the resection fails.
struct MarkPrediction {
  Rigid3d plant_from_camera;
  std::map<int, RoughHit> hits;  // predicted = true
  // Marks a column or another facility hides from that camera position at the
  // planned layout (plant/line_of_sight.h), tag -> why, for people; not in `hits`.
  std::map<int, std::string> hidden;
};
std::optional<MarkPrediction> PredictMarks(const ScanContext& ctx,
                                           const std::map<int, RoughHit>& landmark_hits,
                                           const GuidedSearchOptions& options);

}  // namespace plantshadow
