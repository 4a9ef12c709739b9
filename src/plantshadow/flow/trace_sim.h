// RTLS trace simulator: products that follow known routes through facilities,
// seen by an RTLS with noise, drop-outs, duplicate and out-of-order rows. The
// truth (visits and transports) comes with it, for tests, benchmarks and the
// shipped sample (scenarios/rtls/).
//
// Motion model (plant frame): a product starts at its first facility's work
// point c (flow_layout.h) at start_time, stays there for the step's dwell_s,
// then moves at constant `speed` to the next facility along the straight line
// c_A c_B or the station route c_A -> out(A) -> in(B) -> c_B (path), dwells, and
// so on; its tag stops reporting when the last dwell ends. True transport time
// = route length / speed.
// RTLS model: each tag reports at sample_rate_hz (its own phase), position =
// truth + N(0, noise_sigma^2) per axis, then mapped to the RTLS frame with
// rtls_from_plant. Drop-outs: a Poisson process (dropouts_per_minute) of gaps
// with a duration uniform in [dropout_min_s, dropout_max_s], not within
// quiet_ends_s of a product's first and last report. Rows are written
// interleaved by time; a fraction duplicate_fraction of rows is repeated
// verbatim, a fraction out_of_order_fraction is moved a few rows later (behind
// a later row of the same tag).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/flow/flow_analysis.h"
#include "plantshadow/flow/flow_layout.h"
#include "plantshadow/flow/rtls_transform.h"

namespace plantshadow {

struct RouteStep {
  std::string facility_id;
  double dwell_s = 60.0;
};

struct ProductRoute {
  std::string tag;
  double start_time = 0.0;  // s since epoch
  double speed = 0.8;       // m/s
  DistanceModel path = DistanceModel::kStationRoute;
  std::vector<RouteStep> steps;  // at least 1
};

struct TraceSimOptions {
  unsigned seed = 1;
  double sample_rate_hz = 2.0;
  double noise_sigma = 0.07;  // m, per axis
  double dropouts_per_minute = 1.0;
  double dropout_min_s = 1.0;
  double dropout_max_s = 4.0;
  double quiet_ends_s = 5.0;
  double duplicate_fraction = 0.003;
  double out_of_order_fraction = 0.003;
  Similarity2d rtls_from_plant;  // identity: the RTLS frame is the plant frame

  Status Check() const;
};

struct TrueVisit {
  std::string tag, facility_id;
  double start = 0.0, end = 0.0;  // dwell at the work point
};

struct TrueTransport {
  std::string tag, from_id, to_id;
  double start = 0.0, end = 0.0;
  double length = 0.0;  // m, along the path taken
  double speed = 0.0;   // m/s
};

struct SimRow {
  int tag = 0;  // index into SimulatedTrace::tags
  double t = 0.0;
  double x = 0.0, y = 0.0;  // RTLS frame
};

struct SimulatedTrace {
  std::vector<std::string> tags;
  std::vector<SimRow> rows;  // file order (with duplicates and out-of-order rows)
  std::vector<TrueVisit> visits;
  std::vector<TrueTransport> transports;
  int64_t duplicates = 0;    // rows repeated
  int64_t out_of_order = 0;  // rows moved behind a later row of the same tag
};

// Errors: bad options; a route naming a facility the layout has no zone for;
// a route without steps, a non-positive speed or dwell.
Result<SimulatedTrace> SimulateTrace(const FlowLayout& true_layout, const std::vector<ProductRoute>& routes,
                                     const TraceSimOptions& options);

// The path the simulator moves a product along from `from` to `to`: the straight
// line c_A c_B, or the station route c_A -> out(A) -> in(B) -> c_B.
std::vector<Eigen::Vector2d> SimulatedRoute(const FacilityZone& from, const FacilityZone& to, DistanceModel path);
// Whether a product can physically take that path: no leg meets a facility's
// footprint (without margin) other than one the leg starts or ends in, nor a
// hall column. (A station route that runs back through A's own body, or a
// straight line through a third machine, is not free.)
bool RouteIsFree(const FlowLayout& layout, const FacilityZone& from, const FacilityZone& to, DistanceModel path);

// Random routes for benchmarks and samples: `products` tags starting every
// `stagger_s`, all on `path` (or, without one, alternating station-route and
// straight paths), each starting at a
// random facility and then moving on to a random facility not yet visited that a
// free route (RouteIsFree) leads to, until it has visited `steps` facilities or
// no free route is left; dwell uniform in [min_dwell_s, max_dwell_s], speed
// uniform in [0.6, 1.2] m/s.
std::vector<ProductRoute> MakeRandomRoutes(const FlowLayout& layout, int products, int steps, double start_time,
                                           double stagger_s, double min_dwell_s, double max_dwell_s, unsigned seed,
                                           std::optional<DistanceModel> path = std::nullopt);

// tag_id,timestamp,x,y  (timestamp ISO 8601 UTC with ms, or epoch ms when !iso_time; x, y in mm precision).
std::string SimulatedTraceToCsv(const SimulatedTrace& trace, bool iso_time);
// Quuppa-style JSON Lines: {"tagId":..,"location":[x,y,1.0],"locationTS":ms}.
std::string SimulatedTraceToQuuppaJson(const SimulatedTrace& trace);
// The truth: "kind,tag_id,facility_or_from,to,start,end,duration_s,length_m,speed_m_s" rows.
std::string SimulationTruthToCsv(const SimulatedTrace& trace);

}  // namespace plantshadow
