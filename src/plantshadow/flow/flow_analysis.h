// Material-flow analysis of an RTLS trace on the captured layout (the paper's
// section 5.4): visits, dwell (process) times, transports, distances, speeds.
// Two motion models (FlowOptions::motion): the issue-7 constant-speed model
// (constant_speed_model.h, the default) and the real-carrier model below.
//
// Input: a trace in the PLANT frame (apply rtls_transform.h first) and the
// zones of flow_layout.h (footprint + margin, plus a disc around each AMR
// station). The motion model (issue 18) follows real carriers: they stand
// still anywhere in a zone, accelerate and brake, and the RTLS is noisy
// (sigma 0.1-0.3 m), drops out and sees multipath. Per product (tag):
//  1. Segment (motion_segmentation.h): noise estimated from the track itself,
//     multipath outliers gated, stand-stills found by a velocity test with the
//     noise's own confidence, merged across blips and drop-outs.
//  2. Visits: a stand-still whose position (median of its samples) lies in a
//     zone and that lasts >= min_dwell_s is a visit there; other stand-stills
//     (on the way, or shorter — a pause in another facility's zone) are pauses
//     of the transport they lie in. Motion through a zone is never a visit.
//     Consecutive visits in the same zone are one visit (a carrier re-parked).
//  3. Moves (move_fit.h): between every two consecutive stand-stills, the path
//     (smoothed, simplified) and the moments of first motion (t0) and of
//     arrival (t1), fitted with a trapezoidal speed profile on each end.
//     dwell_start = t1 of the move into the visit, dwell_end = t0 of the move
//     out of it. A visit whose stand-still holds the track's first (last) kept
//     sample is start (end) truncated: the tag was seen only from (until) then,
//     and dwell_start (dwell_end) is that sample's time. Without a fit (a
//     drop-out over the ramp) the end is the midpoint of the bracketing
//     samples and the transport's speed is unknown.
//  4. Transport A -> B (consecutive visits): start = dwell_end A, end =
//     dwell_start B, pauses included; path_length = the moves' path lengths;
//     speed = distance / duration, the distance chosen by speed_distance
//     (default: the path the carrier took, as the RTLS saw it; or the layout's
//     straight or station-route distance). The times do not depend on it.
//     duration_sigma, from the two end fits.
//  5. Per facility: visits, total and mean dwell, busy time = the union of all
//     products' dwell intervals there, utilisation = busy / trace span (first
//     to last sample of the whole trace).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/flow/flow_layout.h"
#include "plantshadow/flow/motion_segmentation.h"
#include "plantshadow/flow/move_fit.h"
#include "plantshadow/flow/rtls_trace.h"

namespace plantshadow {

// kPath: the path the carrier took as the RTLS saw it (move_fit.h); the
// others from the layout (flow_layout.h). The simulator reads kPath as kStraight.
enum class DistanceModel { kStraight, kStationRoute, kPath };

// The issue-7 constant-speed model's parameters (constant_speed_model.h).
struct ConstantSpeedOptions {
  double max_excursion_s = 5.0;    // gaps out of a zone up to this long are bridged
  double stop_radius = 0.4;        // m, about 4 sigma of a +-10 cm RTLS
  int min_stop_samples = 3;
  double min_stop_s = 2.5;         // a shorter run inside the stop circle is a pass, not a stop
  double smoothing_window_s = 1.5;  // path length smoothing
  double path_min_step = 0.5;       // m, path length decimation
};

// kConstantSpeed: the issue-7 model (default; exact on the project's ideal
// traces). kReal: the stand-still / trapezoid model described above (issue 18).
enum class MotionModel { kConstantSpeed, kReal };

struct FlowOptions {
  MotionModel motion = MotionModel::kConstantSpeed;
  double margin = 0.3;          // m, zone = footprint + margin (used when building the layout)
  double min_dwell_s = 10.0;    // stand-stills in a zone shorter than this are pauses, not visits
  DistanceModel speed_distance = DistanceModel::kStationRoute;  // kPath is the right one for kReal
  ConstantSpeedOptions constant_speed;
  SegmentationOptions segmentation;
  MoveFitOptions move_fit;

  Status Check() const;
};

struct Visit {
  int zone = -1;
  std::string facility_id;
  double zone_entry = 0.0;  // first sample in the zone, s since epoch
  double zone_exit = 0.0;   // last sample in the zone
  double dwell_start = 0.0;
  double dwell_end = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // median, plant frame
  int samples = 0;
  bool has_stop = true;  // always: a visit is a stand-still (kept for the CSV)
  double dwell_sigma = 0.0;  // s, from the end fits (truncated sides not counted)
  bool start_truncated = false;
  bool end_truncated = false;

  double Dwell() const { return dwell_end - dwell_start; }
};

struct Transport {
  int from_zone = -1, to_zone = -1;
  std::string from_id, to_id;
  double start = 0.0;  // dwell end at `from`
  double end = 0.0;    // dwell start at `to`
  double straight_distance = 0.0;       // m, |c_B - c_A| from the layout
  double station_distance = 0.0;        // m, |in(B) - out(A)| from the layout
  double station_route_distance = 0.0;  // m, c_A -> out(A) -> in(B) -> c_B
  double path_length = 0.0;             // m, travelled as the RTLS saw it (smoothed path)
  double duration_sigma = 0.0;          // s
  double pauses = 0.0;                  // s, stand-stills on the way
  double speed = 0.0;                   // m/s, layout distance (speed_distance) / Duration()
  double path_speed = 0.0;              // m/s, path_length / Duration()
  bool speed_known = true;

  double Duration() const { return end - start; }
};

struct ProductFlow {
  std::string tag;
  std::vector<Visit> visits;
  std::vector<Transport> transports;  // transports[k] goes from visits[k] to visits[k + 1]
  double first_seen = 0.0, last_seen = 0.0;
  int64_t samples = 0;
  int64_t outliers = 0;      // samples gated as multipath
  double noise_sigma = 0.0;  // m per axis, estimated from the track
  double path_length = 0.0;  // sum of the transports' path lengths
};

// A track's product before its visits: tag, sample count, first and last seen
// (where each motion model's analysis of a track starts).
ProductFlow ProductFlowOf(const TagTrack& track);

struct FacilityFlow {
  std::string id, name;
  int visits = 0;
  double total_dwell = 0.0;  // s
  double mean_dwell = 0.0;   // s
  double busy_time = 0.0;    // s, union of dwell intervals
  double utilisation = 0.0;  // busy_time / trace span
};

struct FlowResult {
  std::vector<ProductFlow> products;
  std::vector<FacilityFlow> facilities;  // one per layout zone, same order
  double trace_start = 0.0, trace_end = 0.0;
  int64_t samples = 0;
  int64_t samples_in_visits = 0;
  int64_t outliers = 0;

  double Span() const { return trace_end - trace_start; }
};

// Errors: options that fail Check(); a layout without zones.
Result<FlowResult> AnalyzeFlow(const RtlsTrace& trace_in_plant, const FlowLayout& layout, const FlowOptions& options);

// Per-sample zone label (step 1 above), exposed for tests and the heatmap: zone index or -1.
int ZoneOf(const FlowLayout& layout, const Eigen::Vector2d& p_in_plant);

}  // namespace plantshadow
