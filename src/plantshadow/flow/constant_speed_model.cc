// The constant-speed motion model (issue 7): see constant_speed_model.h.
#include "plantshadow/flow/constant_speed_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plantshadow::constant_speed_model {
namespace {


struct Run {
  int label;
  size_t first, last;  // sample indices, inclusive
};

// A visit while it is being built: indices of the stop and the samples around it.
struct VisitWork {
  Visit visit;
  size_t stop_first = 0, stop_last = 0;  // indices of the first/last sample within stop_radius
};

double Dist(const RtlsSample& s, const Eigen::Vector2d& c) { return std::hypot(s.x - c.x(), s.y - c.y()); }

double Median(std::vector<double>* v) {
  const size_t mid = v->size() / 2;
  std::nth_element(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(mid), v->end());
  return (*v)[mid];
}

double LayoutDistance(const FacilityZone& a, const FacilityZone& b, DistanceModel model) {
  return model == DistanceModel::kStraight ? StraightDistance(a, b) : StationRouteDistance(a, b);
}

// Path length of samples [a, b]: centred moving average over `window` seconds
// (clipped to [a, b]), decimated to steps >= min_step, ending exactly at the last point.
double SmoothedPathLength(const std::vector<RtlsSample>& s, size_t a, size_t b, double window, double min_step) {
  if (b <= a) return 0.0;
  const double half = 0.5 * window;
  size_t lo = a, hi = a;  // window [lo, hi)
  double sx = 0.0, sy = 0.0;
  Eigen::Vector2d last_kept = Eigen::Vector2d::Zero(), current = Eigen::Vector2d::Zero();
  double length = 0.0;
  bool have = false;
  for (size_t i = a; i <= b; ++i) {
    while (hi <= b && s[hi].t <= s[i].t + half) {
      sx += s[hi].x;
      sy += s[hi].y;
      ++hi;
    }
    while (s[lo].t < s[i].t - half) {
      sx -= s[lo].x;
      sy -= s[lo].y;
      ++lo;
    }
    const double n = static_cast<double>(hi - lo);
    current = {sx / n, sy / n};
    if (!have) {
      last_kept = current;
      have = true;
    } else if ((current - last_kept).norm() >= min_step) {
      length += (current - last_kept).norm();
      last_kept = current;
    }
  }
  length += (current - last_kept).norm();
  return length;
}

double RouteLength(const std::vector<Eigen::Vector2d>& r) {
  double d = 0.0;
  for (size_t i = 1; i < r.size(); ++i) d += (r[i] - r[i - 1]).norm();
  return d;
}

// Arc length along the polyline `r` of the point of `r` nearest to p.
double ArcLengthOfNearest(const std::vector<Eigen::Vector2d>& r, const Eigen::Vector2d& p) {
  double best_d2 = std::numeric_limits<double>::infinity(), best_s = 0.0, s0 = 0.0;
  for (size_t i = 1; i < r.size(); ++i) {
    const Eigen::Vector2d seg = r[i] - r[i - 1];
    const double len2 = seg.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - r[i - 1]).dot(seg) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (r[i - 1] + u * seg - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s0 + u * std::sqrt(len2);
    }
    s0 += std::sqrt(len2);
  }
  return best_s;
}

// Stationary samples on each side of a move that the move fit sees (they pin its ends).
constexpr double kPlateauS = 3.0;

// The constant-speed move between two stops (step 4), fitted by least squares
// (Levenberg-Marquardt) to the progress p_i of the samples at t_i:
//   h(t) = pa + (pb - pa) clamp((t - t0) / (t1 - t0), 0, 1).
// (*t0, *t1) come in as the starting point. false (unchanged) when fewer than
// two samples lie strictly inside the fitted move (the ends are not determined).
bool FitMove(const std::vector<double>& t, const std::vector<double>& p, double pa, double pb, double* t0,
             double* t1) {
  const double d = pb - pa;
  const auto cost = [&](double a, double b) {
    double c = 0.0;
    for (size_t i = 0; i < t.size(); ++i) {
      const double r = p[i] - (pa + d * std::clamp((t[i] - a) / (b - a), 0.0, 1.0));
      c += r * r;
    }
    return c;
  };
  double a = *t0, b = *t1;
  if (!(b - a > 1e-3) || !(std::abs(d) > 0.0)) return false;
  double c = cost(a, b), lambda = 1e-3;
  for (int iter = 0; iter < 50; ++iter) {
    double h00 = 0.0, h01 = 0.0, h11 = 0.0, g0 = 0.0, g1 = 0.0;
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] <= a || t[i] >= b) continue;
      const double u = (t[i] - a) / (b - a);
      const double r = p[i] - (pa + d * u);
      const double j0 = d * (u - 1.0) / (b - a), j1 = -d * u / (b - a);  // dh/dt0, dh/dt1
      h00 += j0 * j0;
      h01 += j0 * j1;
      h11 += j1 * j1;
      g0 += j0 * r;
      g1 += j1 * r;
    }
    const double m00 = h00 * (1.0 + lambda), m11 = h11 * (1.0 + lambda), det = m00 * m11 - h01 * h01;
    if (!(det > 0.0)) return false;
    const double da = (m11 * g0 - h01 * g1) / det, db = (m00 * g1 - h01 * g0) / det;
    const double na = a + da, nb = b + db;
    const double nc = nb - na > 1e-3 ? cost(na, nb) : std::numeric_limits<double>::infinity();
    if (nc <= c) {
      a = na;
      b = nb;
      c = nc;
      lambda = std::max(lambda * 0.1, 1e-9);
      if (std::abs(da) + std::abs(db) < 1e-5) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) break;
    }
  }
  int inside = 0;
  for (const double ti : t) inside += ti > a && ti < b;
  if (inside < 2) return false;
  *t0 = a;
  *t1 = b;
  return true;
}

std::vector<Run> MakeRuns(const std::vector<int>& labels) {
  std::vector<Run> runs;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (!runs.empty() && runs.back().label == labels[i]) {
      runs.back().last = i;
    } else {
      runs.push_back({labels[i], i, i});
    }
  }
  return runs;
}

// Step 1: runs of consecutive samples with the same zone label (-1 = none).
std::vector<Run> ZoneRuns(const std::vector<RtlsSample>& s, const FlowLayout& layout) {
  std::vector<int> labels(s.size());
  for (size_t i = 0; i < s.size(); ++i) labels[i] = ZoneOf(layout, {s[i].x, s[i].y});
  return MakeRuns(labels);
}

// Step 2a: a zone run that returns to an earlier run of the same zone within
// max_excursion_s joins it (the excursion between them is dropped).
bool JoinEarlierRun(const Run& r, const std::vector<RtlsSample>& s, double max_excursion_s, std::vector<Run>* runs) {
  if (r.label < 0) return false;
  for (size_t m = runs->size(); m-- > 0;) {
    if (s[r.first].t - s[(*runs)[m].last].t > max_excursion_s) return false;
    if ((*runs)[m].label == r.label) {
      runs->resize(m + 1);
      runs->back().last = r.last;
      return true;
    }
  }
  return false;
}

std::vector<Run> BridgeExcursions(const std::vector<Run>& raw, const std::vector<RtlsSample>& s,
                                  double max_excursion_s) {
  std::vector<Run> runs;
  for (const Run& r : raw) {
    if (JoinEarlierRun(r, s, max_excursion_s, &runs)) continue;
    if (!runs.empty() && runs.back().label == r.label) {
      runs.back().last = r.last;
    } else {
      runs.push_back(r);
    }
  }
  return runs;
}

// Step 2b: zone runs of at least min_dwell_s are visits; shorter ones are pass-throughs.
std::vector<Run> VisitRuns(const std::vector<Run>& runs, const std::vector<RtlsSample>& s, double min_dwell_s) {
  std::vector<Run> visits;
  for (const Run& r : runs) {
    if (r.label >= 0 && s[r.last].t - s[r.first].t >= min_dwell_s) visits.push_back(r);
  }
  return visits;
}

// The stop within a visit run (see the header): runs of consecutive samples
// within stop_radius of `centre`; runs shorter than min_stop_s are passes; the
// rest merge across gaps <= max_excursion_s; the longest merged run is the stop.
struct StopRun {
  size_t first, last;
  int count;
};

StopRun FindStop(const std::vector<RtlsSample>& s, const Run& r, const Eigen::Vector2d& centre,
              const ConstantSpeedOptions& o) {
  std::vector<StopRun> clusters;
  for (size_t i = r.first; i <= r.last; ++i) {
    if (Dist(s[i], centre) > o.stop_radius) continue;
    if (!clusters.empty() && clusters.back().last + 1 == i) {
      clusters.back().last = i;
      ++clusters.back().count;
    } else {
      clusters.push_back({i, i, 1});
    }
  }
  std::vector<StopRun> merged;
  for (const StopRun& c : clusters) {
    if (s[c.last].t - s[c.first].t < o.min_stop_s) continue;
    if (!merged.empty() && s[c.first].t - s[merged.back().last].t <= o.max_excursion_s) {
      merged.back().last = c.last;
      merged.back().count += c.count;
    } else {
      merged.push_back(c);
    }
  }
  StopRun stop{r.last + 1, r.first, 0};
  double best = -1.0;
  for (const StopRun& c : merged) {
    if (s[c.last].t - s[c.first].t > best) {
      best = s[c.last].t - s[c.first].t;
      stop = c;
    }
  }
  return stop;
}

// Step 3: the visit of a zone run, its median position and its stop (the whole
// run when the stop has fewer than min_stop_samples samples).
VisitWork MakeVisitWork(const Run& r, const std::vector<RtlsSample>& s, const FlowLayout& layout,
                        const ConstantSpeedOptions& o) {
  VisitWork w;
  Visit& v = w.visit;
  v.zone = r.label;
  v.facility_id = layout.zones[static_cast<size_t>(r.label)].id;
  v.zone_entry = s[r.first].t;
  v.zone_exit = s[r.last].t;
  v.samples = static_cast<int>(r.last - r.first + 1);
  std::vector<double> xs, ys;
  for (size_t i = r.first; i <= r.last; ++i) {
    xs.push_back(s[i].x);
    ys.push_back(s[i].y);
  }
  v.position = {Median(&xs), Median(&ys)};
  const StopRun stop = FindStop(s, r, v.position, o);
  size_t f = stop.first, l = stop.last;
  if (stop.count < o.min_stop_samples) {
    v.has_stop = false;
    f = r.first;
    l = r.last;
  }
  w.stop_first = f;
  w.stop_last = l;
  v.start_truncated = f == 0;
  v.end_truncated = l + 1 == s.size();
  v.dwell_start = s[f].t;
  v.dwell_end = s[l].t;
  return w;
}

// The move's leave/arrive times of step 4, before the move fit: the least-squares
// line progress = v (t - t_leave) through the moving samples a..b, or (too few
// of them) the last and first stop samples.
void LineMoveTimes(const std::vector<RtlsSample>& s, const VisitWork& A, const VisitWork& B,
                   const std::vector<Eigen::Vector2d>& route, double L, double stop_radius, double* t_leave,
                   double* t_arrive) {
  const size_t a = A.stop_last + 1, b = B.stop_first - 1;  // B.stop_first > A.stop_last >= 0
  *t_leave = s[A.stop_last].t;
  *t_arrive = s[B.stop_first].t;
  if (!(a <= b && s[b].t > s[a].t)) return;
  double mt = 0.0, ms = 0.0;
  const double m = static_cast<double>(b - a + 1);
  std::vector<double> prog;
  for (size_t i = a; i <= b; ++i) {
    prog.push_back(ArcLengthOfNearest(route, {s[i].x, s[i].y}));
    mt += s[i].t - s[a].t;
    ms += prog.back();
  }
  mt /= m;
  ms /= m;
  double stt = 0.0, sts = 0.0;
  for (size_t i = a; i <= b; ++i) {
    const double dt = s[i].t - s[a].t - mt;
    stt += dt * dt;
    sts += dt * (prog[i - a] - ms);
  }
  if (!(stt > 0.0 && sts > 0.0)) return;
  const double v = sts / stt;
  const double t_mean = s[a].t + mt;
  const double sa = ms - v * (t_mean - s[a].t), sb = ms + v * (s[b].t - t_mean);  // on the fitted line
  *t_leave = std::clamp(s[a].t - sa / v, s[A.stop_last].t - stop_radius / v, s[a].t);
  *t_arrive = std::clamp(s[b].t + (L - sb) / v, s[b].t, s[B.stop_first].t + stop_radius / v);
}

// Step 4 for one pair of consecutive visits: the constant-speed move fitted to
// the progress along the layout route A -> B (a sample's progress is the arc
// length of its nearest route point) over the moving samples and kPlateauS of
// each stop. false when either visit has no stop or the fit is not determined.
bool FitTransportMove(const std::vector<RtlsSample>& s, const VisitWork& A, const VisitWork& B,
                      const FlowLayout& layout, const FlowOptions& fo, double* speed, double* t_leave,
                      double* t_arrive) {
  const FacilityZone& za = layout.zones[static_cast<size_t>(A.visit.zone)];
  const FacilityZone& zb = layout.zones[static_cast<size_t>(B.visit.zone)];
  if (!A.visit.has_stop || !B.visit.has_stop || !(s[B.stop_first].t > s[A.stop_last].t)) return false;
  const std::vector<Eigen::Vector2d> route = fo.speed_distance == DistanceModel::kStraight
                                                 ? std::vector<Eigen::Vector2d>{za.centre, zb.centre}
                                                 : StationRoute(za, zb);
  const double L = RouteLength(route);
  LineMoveTimes(s, A, B, route, L, fo.constant_speed.stop_radius, t_leave, t_arrive);
  size_t i0 = A.stop_last, i1 = B.stop_first;
  while (i0 > A.stop_first && s[i0 - 1].t >= s[A.stop_last].t - kPlateauS) --i0;
  while (i1 < B.stop_last && s[i1 + 1].t <= s[B.stop_first].t + kPlateauS) ++i1;
  std::vector<double> ts, ps, before, after;
  for (size_t i = i0; i <= i1; ++i) {
    ts.push_back(s[i].t);
    ps.push_back(ArcLengthOfNearest(route, {s[i].x, s[i].y}));
    if (s[i].t <= s[A.stop_last].t) before.push_back(ps.back());
    if (s[i].t >= s[B.stop_first].t) after.push_back(ps.back());
  }
  const double pa = before.empty() ? 0.0 : Median(&before), pb = after.empty() ? L : Median(&after);
  if (!FitMove(ts, ps, pa, pb, t_leave, t_arrive)) return false;
  *t_leave = std::max(*t_leave, s[A.stop_first].t);
  *t_arrive = std::min(*t_arrive, s[B.stop_last].t);
  if (!(*t_arrive > *t_leave)) return false;
  *speed = L / (*t_arrive - *t_leave);
  return true;
}

// Step 5: dwell start/end of visit k from the fitted moves; a visit without a
// fitted move on one side uses the other side's speed (the track's first or
// last visit) or the midpoint between the stop's edge sample and its neighbour.
void SetDwellTimes(const std::vector<RtlsSample>& s, const ConstantSpeedOptions& o, size_t k, size_t n,
                   const std::vector<double>& speed, double arrive, double leave, VisitWork* w) {
  Visit& v = w->visit;
  const size_t f = w->stop_first, l = w->stop_last;
  const double v_other = k + 1 < n ? speed[k] : (k > 0 ? speed[k - 1] : std::nan(""));
  if (!v.start_truncated) {
    if (std::isfinite(arrive)) {
      v.dwell_start = arrive;
    } else if (k == 0 && std::isfinite(v_other) && v.has_stop) {
      v.dwell_start = std::clamp(s[f - 1].t + Dist(s[f - 1], v.position) / v_other, s[f - 1].t,
                                 s[f].t + o.stop_radius / v_other);
    } else {
      v.dwell_start = 0.5 * (s[f - 1].t + s[f].t);
    }
  }
  if (!v.end_truncated) {
    if (std::isfinite(leave)) {
      v.dwell_end = leave;
    } else if (k + 1 == n && std::isfinite(k > 0 ? speed[k - 1] : std::nan("")) && v.has_stop) {
      const double vv = speed[k - 1];
      v.dwell_end = std::clamp(s[l + 1].t - Dist(s[l + 1], v.position) / vv, s[l].t - o.stop_radius / vv, s[l + 1].t);
    } else {
      v.dwell_end = 0.5 * (s[l].t + s[l + 1].t);
    }
  }
}

// Step 6: the transport between two consecutive visits, its distances and speeds.
Transport ConstantSpeedTransport(const std::vector<RtlsSample>& s, const VisitWork& wa, const VisitWork& wb,
                        bool speed_fitted, const FlowLayout& layout, const FlowOptions& fo) {
  const Visit& A = wa.visit;
  const Visit& B = wb.visit;
  const FacilityZone& za = layout.zones[static_cast<size_t>(A.zone)];
  const FacilityZone& zb = layout.zones[static_cast<size_t>(B.zone)];
  Transport t;
  t.from_zone = A.zone;
  t.to_zone = B.zone;
  t.from_id = za.id;
  t.to_id = zb.id;
  t.start = A.dwell_end;
  t.end = B.dwell_start;
  t.straight_distance = StraightDistance(za, zb);
  t.station_distance = StationDistance(za, zb);
  t.station_route_distance = StationRouteDistance(za, zb);
  t.speed_known = speed_fitted;
  const size_t a = wa.stop_last + 1, b = wb.stop_first - 1;
  t.path_length = a <= b ? Dist(s[a], A.position) + Dist(s[b], B.position) +
                               SmoothedPathLength(s, a, b, fo.constant_speed.smoothing_window_s,
                                                  fo.constant_speed.path_min_step)
                         : (B.position - A.position).norm();
  const double duration = t.Duration();
  if (duration > 0.0) {
    t.speed = (fo.speed_distance == DistanceModel::kPath ? t.path_length : LayoutDistance(za, zb, fo.speed_distance)) /
              duration;
    t.path_speed = t.path_length / duration;
  } else {
    t.speed_known = false;
  }
  return t;
}

}  // namespace

ProductFlow AnalyzeTrackConstantSpeed(const TagTrack& track, const FlowLayout& layout, const FlowOptions& fo) {
  const ConstantSpeedOptions& o = fo.constant_speed;
  ProductFlow product = ProductFlowOf(track);
  const std::vector<RtlsSample>& s = track.samples;
  if (s.empty()) return product;

  const std::vector<Run> runs = BridgeExcursions(ZoneRuns(s, layout), s, o.max_excursion_s);
  std::vector<VisitWork> work;
  for (const Run& r : VisitRuns(runs, s, fo.min_dwell_s)) work.push_back(MakeVisitWork(r, s, layout, o));

  const size_t n = work.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> speed(n > 0 ? n - 1 : 0, nan), leave(n, nan), arrive(n, nan);
  for (size_t k = 0; k + 1 < n; ++k) {
    double v = nan, t_leave = nan, t_arrive = nan;
    if (!FitTransportMove(s, work[k], work[k + 1], layout, fo, &v, &t_leave, &t_arrive)) continue;
    speed[k] = v;
    leave[k] = t_leave;
    arrive[k + 1] = t_arrive;
  }
  for (size_t k = 0; k < n; ++k) SetDwellTimes(s, o, k, n, speed, arrive[k], leave[k], &work[k]);
  for (size_t k = 0; k < n; ++k) product.visits.push_back(work[k].visit);
  for (size_t k = 0; k + 1 < n; ++k) {
    Transport t = ConstantSpeedTransport(s, work[k], work[k + 1], std::isfinite(speed[k]), layout, fo);
    product.path_length += t.path_length;
    product.transports.push_back(t);
  }
  return product;
}

}  // namespace plantshadow::constant_speed_model
