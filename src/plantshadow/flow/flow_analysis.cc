#include "plantshadow/flow/flow_analysis.h"

#include "plantshadow/flow/constant_speed_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plantshadow {
namespace {

// A stand-still with its role (step 2): a visit at `zone` or a pause on the way.
struct Stop {
  StandStill still;
  int zone = -1;
  bool visit = false;
};

// The moments a stand-still is entered and left, from the moves around it (step 3).
struct StopTimes {
  double start = 0.0, end = 0.0;
  double sigma_start = 0.0, sigma_end = 0.0;
  bool start_fitted = false, end_fitted = false;
  bool start_truncated = false, end_truncated = false;
};

// Step 2: roles of the stand-stills; consecutive visits in one zone merged.
std::vector<Stop> ClassifyStops(const Segmentation& seg, const FlowLayout& layout, const FlowOptions& o) {
  std::vector<Stop> stops;
  for (const StandStill& still : seg.stills) {
    Stop stop;
    stop.still = still;
    stop.zone = ZoneOf(layout, still.position);
    stop.visit = stop.zone >= 0 && still.t_last - still.t_first >= o.min_dwell_s;
    // The same zone again with only pauses in between: one visit (re-parked).
    size_t k = stops.size();
    while (k > 0 && !stops[k - 1].visit) --k;
    if (stop.visit && k > 0 && stops[k - 1].zone == stop.zone) {
      Stop& prev = stops[k - 1];
      prev.still.last = still.last;
      prev.still.t_last = still.t_last;
      prev.still.samples += still.samples;
      stops.resize(k);
      continue;
    }
    stops.push_back(stop);
  }
  return stops;
}

size_t FirstKept(const std::vector<bool>& outlier) {
  size_t i = 0;
  while (i < outlier.size() && outlier[i]) ++i;
  return i;
}

size_t LastKept(const std::vector<bool>& outlier) {
  size_t i = outlier.size();
  while (i > 0 && outlier[i - 1]) --i;
  return i == 0 ? 0 : i - 1;
}

// Step 3: every move between consecutive stops fitted; the stops' entry and exit times.
std::vector<StopTimes> TimeStops(const std::vector<RtlsSample>& s, const Segmentation& seg,
                                 const std::vector<Stop>& stops, const FlowOptions& o, std::vector<MoveFit>* moves) {
  std::vector<StopTimes> times(stops.size());
  const size_t first_kept = FirstKept(seg.outlier), last_kept = LastKept(seg.outlier);
  for (size_t k = 0; k < stops.size(); ++k) {
    const StandStill& st = stops[k].still;
    StopTimes& x = times[k];
    x.start_truncated = st.first <= first_kept;
    x.end_truncated = st.last >= last_kept;
    // Fallbacks: the midpoints of the bracketing samples (or the track's end).
    x.start = x.start_truncated ? st.t_first : 0.5 * (s[st.first - 1].t + st.t_first);
    x.end = x.end_truncated ? st.t_last : 0.5 * (st.t_last + s[st.last + 1].t);
  }
  moves->assign(stops.size() > 0 ? stops.size() - 1 : 0, MoveFit{});
  for (size_t k = 0; k + 1 < stops.size(); ++k) {
    const StandStill& a = stops[k].still;
    const StandStill& b = stops[k + 1].still;
    (*moves)[k] = FitMove(s, seg.outlier, a.first, b.last, a.position, a.last, b.position, b.first, seg.sigma,
                          o.move_fit);
  }
  if (o.move_fit.shared_accel && o.move_fit.symmetric_ramps) {
    std::vector<MoveFit*> whole;
    for (MoveFit& m : *moves) whole.push_back(&m);
    SharedAccelRefit(whole, seg.sigma, o.move_fit);
  }
  for (size_t k = 0; k + 1 < stops.size(); ++k) {
    const StandStill& a = stops[k].still;
    const StandStill& b = stops[k + 1].still;
    const MoveFit& m = (*moves)[k];
    if (m.departure.ok && m.departure.t > a.t_first && m.departure.t < s[b.first].t) {
      times[k].end = m.departure.t;
      times[k].sigma_end = m.departure.sigma_t;
      times[k].end_fitted = true;
    }
    if (m.arrival.ok && m.arrival.t < b.t_last && m.arrival.t > s[a.last].t) {
      times[k + 1].start = m.arrival.t;
      times[k + 1].sigma_start = m.arrival.sigma_t;
      times[k + 1].start_fitted = true;
    }
  }
  // The track's first arrival and last departure, when it starts or ends moving.
  if (!stops.empty() && !times.front().start_truncated) {
    const StandStill& b = stops.front().still;
    const MoveFit m = FitMove(s, seg.outlier, first_kept, b.last, std::nullopt, 0, b.position, b.first, seg.sigma,
                              o.move_fit);
    if (m.arrival.ok && m.arrival.t < b.t_last && m.arrival.t > s[first_kept].t) {
      times.front().start = m.arrival.t;
      times.front().sigma_start = m.arrival.sigma_t;
      times.front().start_fitted = true;
    }
  }
  if (!stops.empty() && !times.back().end_truncated) {
    const StandStill& a = stops.back().still;
    const MoveFit m = FitMove(s, seg.outlier, a.first, last_kept, a.position, a.last, std::nullopt, 0, seg.sigma,
                              o.move_fit);
    if (m.departure.ok && m.departure.t > a.t_first && m.departure.t < s[last_kept].t) {
      times.back().end = m.departure.t;
      times.back().sigma_end = m.departure.sigma_t;
      times.back().end_fitted = true;
    }
  }
  return times;
}

Visit MakeVisit(const std::vector<RtlsSample>& s, const Stop& stop, const StopTimes& x, const FlowLayout& layout) {
  Visit v;
  v.zone = stop.zone;
  v.facility_id = layout.zones[static_cast<size_t>(stop.zone)].id;
  v.position = stop.still.position;
  v.dwell_start = x.start;
  v.dwell_end = x.end;
  v.start_truncated = x.start_truncated;
  v.end_truncated = x.end_truncated;
  v.dwell_sigma = std::hypot(x.start_truncated ? 0.0 : x.sigma_start, x.end_truncated ? 0.0 : x.sigma_end);
  // Zone entry and exit: the samples around the stand-still that are still in the zone.
  const FacilityZone& z = layout.zones[static_cast<size_t>(stop.zone)];
  size_t first = stop.still.first, last = stop.still.last;
  while (first > 0 && z.Contains({s[first - 1].x, s[first - 1].y})) --first;
  while (last + 1 < s.size() && z.Contains({s[last + 1].x, s[last + 1].y})) ++last;
  v.zone_entry = s[first].t;
  v.zone_exit = s[last].t;
  v.samples = static_cast<int>(last - first + 1);
  return v;
}

double LayoutDistance(const FacilityZone& a, const FacilityZone& b, DistanceModel model) {
  return model == DistanceModel::kStraight ? StraightDistance(a, b) : StationRouteDistance(a, b);
}

// Step 4: the transport from the visit at stop ia to the visit at stop ib.
Transport MakeTransport(const std::vector<Stop>& stops, const std::vector<StopTimes>& times,
                        const std::vector<MoveFit>& moves, size_t ia, size_t ib, const FlowLayout& layout,
                        const FlowOptions& o) {
  const FacilityZone& za = layout.zones[static_cast<size_t>(stops[ia].zone)];
  const FacilityZone& zb = layout.zones[static_cast<size_t>(stops[ib].zone)];
  Transport t;
  t.from_zone = stops[ia].zone;
  t.to_zone = stops[ib].zone;
  t.from_id = za.id;
  t.to_id = zb.id;
  t.start = times[ia].end;
  t.end = times[ib].start;
  t.straight_distance = StraightDistance(za, zb);
  t.station_distance = StationDistance(za, zb);
  t.station_route_distance = StationRouteDistance(za, zb);
  for (size_t k = ia; k < ib; ++k) t.path_length += moves[k].length;
  for (size_t k = ia + 1; k < ib; ++k) t.pauses += times[k].end - times[k].start;
  t.duration_sigma = std::hypot(times[ia].sigma_end, times[ib].sigma_start);
  t.speed_known = times[ia].end_fitted && times[ib].start_fitted;
  const double duration = t.Duration();
  if (duration > 0.0) {
    const double distance = o.speed_distance == DistanceModel::kPath ? t.path_length
                                                                      : LayoutDistance(za, zb, o.speed_distance);
    t.speed = distance / duration;
    t.path_speed = t.path_length / duration;
  } else {
    t.speed_known = false;
  }
  return t;
}

ProductFlow AnalyzeTrack(const TagTrack& track, const FlowLayout& layout, const FlowOptions& o) {
  ProductFlow product = ProductFlowOf(track);
  const std::vector<RtlsSample>& s = track.samples;
  if (s.empty()) return product;
  const Segmentation seg = SegmentTrack(s, o.segmentation);
  product.outliers = seg.outliers;
  product.noise_sigma = seg.sigma;
  const std::vector<Stop> stops = ClassifyStops(seg, layout, o);
  std::vector<MoveFit> moves;
  const std::vector<StopTimes> times = TimeStops(s, seg, stops, o, &moves);
  std::vector<size_t> visit_stops;
  for (size_t k = 0; k < stops.size(); ++k) {
    if (!stops[k].visit) continue;
    product.visits.push_back(MakeVisit(s, stops[k], times[k], layout));
    visit_stops.push_back(k);
  }
  for (size_t k = 0; k + 1 < visit_stops.size(); ++k) {
    product.transports.push_back(MakeTransport(stops, times, moves, visit_stops[k], visit_stops[k + 1], layout, o));
    product.path_length += product.transports.back().path_length;
  }
  return product;
}

void AddFacilityFigures(const std::vector<std::vector<std::pair<double, double>>>& intervals, double span,
                        FlowResult* result) {
  for (size_t i = 0; i < result->facilities.size(); ++i) {
    FacilityFlow& f = result->facilities[i];
    f.mean_dwell = f.visits > 0 ? f.total_dwell / f.visits : 0.0;
    std::vector<std::pair<double, double>> iv = intervals[i];
    std::sort(iv.begin(), iv.end());
    double busy = 0.0, cur_start = 0.0, cur_end = -std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : iv) {
      if (a > cur_end) {
        if (std::isfinite(cur_end)) busy += cur_end - cur_start;
        cur_start = a;
        cur_end = b;
      } else {
        cur_end = std::max(cur_end, b);
      }
    }
    if (std::isfinite(cur_end)) busy += cur_end - cur_start;
    f.busy_time = busy;
    f.utilisation = span > 0.0 ? busy / span : 0.0;
  }
}

}  // namespace

ProductFlow ProductFlowOf(const TagTrack& track) {
  ProductFlow product;
  product.tag = track.tag;
  product.samples = static_cast<int64_t>(track.samples.size());
  if (track.samples.empty()) return product;
  product.first_seen = track.samples.front().t;
  product.last_seen = track.samples.back().t;
  return product;
}

Status FlowOptions::Check() const {
  if (!std::isfinite(margin) || margin < 0.0) return MakeError(ErrorCode::kInvalidArgument, "flow: margin must be >= 0 m");
  if (!std::isfinite(min_dwell_s) || !(min_dwell_s > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "flow: min_dwell_s must be > 0");
  }
  const ConstantSpeedOptions& c = constant_speed;
  if (!std::isfinite(c.max_excursion_s) || c.max_excursion_s < 0.0 || !(c.stop_radius > 0.0) ||
      c.min_stop_samples < 1 || !(c.min_stop_s >= 0.0) || !(c.smoothing_window_s > 0.0) || !(c.path_min_step >= 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "flow: constant-speed model options out of range");
  }
  return segmentation.Check();
}

int ZoneOf(const FlowLayout& layout, const Eigen::Vector2d& p) {
  // Inside several zones: the one p is deepest in (inside a footprint or at a
  // station beats a margin), then the nearest centre.
  int best = -1;
  double best_out = std::numeric_limits<double>::infinity(), best_d2 = best_out;
  for (size_t i = 0; i < layout.zones.size(); ++i) {
    const FacilityZone& z = layout.zones[i];
    if (!z.Contains(p)) continue;
    const double out = z.DistanceOutside(p);
    const double d2 = (p - z.centre).squaredNorm();
    if (out < best_out - 1e-9 || (std::abs(out - best_out) <= 1e-9 && d2 < best_d2)) {
      best_out = out;
      best_d2 = d2;
      best = static_cast<int>(i);
    }
  }
  return best;
}

Result<FlowResult> AnalyzeFlow(const RtlsTrace& trace, const FlowLayout& layout, const FlowOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  if (layout.zones.empty()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "flow: the layout has no facility zones (no facility was found in the capture)");
  }
  FlowResult result;
  result.trace_start = trace.StartTime();
  result.trace_end = trace.EndTime();
  result.facilities.resize(layout.zones.size());
  for (size_t i = 0; i < layout.zones.size(); ++i) {
    result.facilities[i].id = layout.zones[i].id;
    result.facilities[i].name = layout.zones[i].name;
  }
  std::vector<std::vector<std::pair<double, double>>> intervals(layout.zones.size());
  for (const TagTrack& track : trace.tracks) {
    ProductFlow p = options.motion == MotionModel::kReal
                        ? AnalyzeTrack(track, layout, options)
                        : constant_speed_model::AnalyzeTrackConstantSpeed(track, layout, options);
    result.samples += p.samples;
    result.outliers += p.outliers;
    for (const Visit& v : p.visits) {
      result.samples_in_visits += v.samples;
      FacilityFlow& f = result.facilities[static_cast<size_t>(v.zone)];
      ++f.visits;
      f.total_dwell += v.Dwell();
      intervals[static_cast<size_t>(v.zone)].emplace_back(v.dwell_start, v.dwell_end);
    }
    result.products.push_back(std::move(p));
  }
  AddFacilityFigures(intervals, result.Span(), &result);
  return result;
}

}  // namespace plantshadow
