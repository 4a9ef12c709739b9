// Material-flow analysis of an RTLS trace on the captured layout (the paper's
// section 5.4): visits, dwell (process) times, transports, distances, speeds.
//
// Input: a trace in the PLANT frame (apply rtls_transform.h first) and the
// zones of flow_layout.h. Per product (tag), samples sorted by time:
//  1. Label: each sample gets the zone that contains it (footprint + margin;
//     where zones overlap, the one with the nearest centre) or "transport".
//  2. Hysteresis (noise ~ +-10 cm, drop-outs):
//     a. bridge: a run outside zone Z between two runs inside Z whose gap
//        (last sample in Z -> next sample in Z) is <= max_excursion_s becomes
//        part of Z (a short step out across the border is no departure);
//     b. minimum dwell: a run inside a zone lasting < min_dwell_s (first to last
//        sample) is a pass-through, relabelled transport (a short step in across
//        a border, or crossing a zone on the way, is no visit).
//     Each remaining zone run is one visit. A drop-out inside a zone changes
//     nothing (the run continues across the gap).
//  3. Dwell within a visit: c = the component-wise median of the visit's
//     samples (where the product stood). Runs of consecutive samples within
//     stop_radius of c (a drop-out inside the circle does not end a run)
//     lasting < min_stop_s are passes (moving by); the other runs merge across
//     gaps <= max_excursion_s (a noise outlier or a short step away); the
//     longest merged run is the stop (first sample f, last l). Without one
//     (or with < min_stop_samples samples) the visit has no stop and its dwell
//     is its zone time, first to last sample.
//     The dwell's ends are extrapolated from the nearest moving sample at the
//     adjacent transport's speed v (constant-speed approach along a straight
//     last leg): dwell_start = t[f-1] + |p[f-1] - c| / v,
//     dwell_end = t[l+1] - |p[l+1] - c| / v. This makes the times independent
//     of stop_radius and of drop-outs at the moment of arrival or departure.
//  4. Transport A -> B (consecutive visits): with a = l_A + 1, b = f_B - 1 and
//     L the layout distance (DistanceModel: straight c_A c_B, or the station
//     route c_A -> out(A) -> in(B) -> c_B of flow_layout.h), each sample's
//     progress p_i is the arc length of its nearest point on that route. The
//     move is fitted by least squares (Levenberg-Marquardt) to the samples from
//     3 s before l_A to 3 s after f_B, stop samples included:
//       p(t) = p_A + (p_B - p_A) clamp((t - t_leave) / (t_arrive - t_leave), 0, 1),
//     p_A, p_B the median progress of the stop samples in that window, starting
//     from the line through the moving samples a..b. The stationary samples pin
//     the ends, so neither stop_radius nor a drop-out at departure biases them.
//     dwell_end_A = t_leave, dwell_start_B = t_arrive (this replaces the
//     extrapolation of step 3), T = t_arrive - t_leave, speed = L / T: the
//     paper's "real distance between the facilities from the layout combined
//     with the time records". Precision: about (sigma / v) sqrt(12 / n) in T for
//     n moving samples, so a 2.5 m hop at 1 m/s seen at 2 Hz with 7 cm noise has
//     a speed sigma of about 4 %. path_length is what the product travelled as
//     the RTLS saw it: the samples a..b smoothed (centred moving average over
//     smoothing_window_s), decimated to steps >= path_min_step, plus the legs
//     |p_a - c_A| and |p_b - c_B|. With fewer than two samples inside the fitted
//     move (a drop-out over the whole transport) the speed is unknown: the
//     dwell ends are the midpoints of the bracketing samples, speed_known = false.
//     A visit at a track's start or end without a transport on that side uses
//     the other side's v; a track that starts (ends) inside the stop starts
//     (ends) the dwell at its first (last) sample: start_truncated/end_truncated.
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
#include "plantshadow/flow/rtls_trace.h"

namespace plantshadow {

enum class DistanceModel { kStraight, kStationRoute };

struct FlowOptions {
  double margin = 0.3;             // m, zone = footprint + margin (used when building the layout)
  double min_dwell_s = 10.0;       // zone runs shorter than this are pass-throughs
  double max_excursion_s = 5.0;    // gaps out of a zone up to this long are bridged
  double stop_radius = 0.4;        // m, about 4 sigma of a +-10 cm RTLS
  int min_stop_samples = 3;
  double min_stop_s = 2.5;         // a shorter run inside the stop circle is a pass, not a stop
  DistanceModel speed_distance = DistanceModel::kStationRoute;
  double smoothing_window_s = 1.5;  // path length smoothing
  double path_min_step = 0.5;       // m, path length decimation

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
  bool has_stop = true;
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
  double path_length = 0.0;             // m, travelled as the RTLS saw it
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
  double path_length = 0.0;  // sum of the transports' path lengths
};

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

  double Span() const { return trace_end - trace_start; }
};

// Errors: options that fail Check(); a layout without zones.
Result<FlowResult> AnalyzeFlow(const RtlsTrace& trace_in_plant, const FlowLayout& layout, const FlowOptions& options);

// Per-sample zone label (step 1 above), exposed for tests and the heatmap: zone index or -1.
int ZoneOf(const FlowLayout& layout, const Eigen::Vector2d& p_in_plant);

}  // namespace plantshadow
