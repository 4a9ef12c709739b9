#include "plantshadow/flow/trace_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "plantshadow/flow/rtls_trace.h"

namespace plantshadow {
namespace {

// One piece of a product's timeline: standing at `points[0]`, or moving along `points`.
struct Piece {
  double t0 = 0.0, t1 = 0.0;
  std::vector<Eigen::Vector2d> points;
  std::vector<double> cumulative;  // arc length at each point
  double speed = 0.0;

  Eigen::Vector2d At(double t) const {
    if (points.size() == 1) return points[0];
    const double d = std::clamp((t - t0) * speed, 0.0, cumulative.back());
    size_t k = 1;
    while (k + 1 < points.size() && cumulative[k] < d) ++k;
    const double seg = cumulative[k] - cumulative[k - 1];
    const double f = seg > 0.0 ? (d - cumulative[k - 1]) / seg : 0.0;
    return points[k - 1] + f * (points[k] - points[k - 1]);
  }
};

double PathLength(const std::vector<Eigen::Vector2d>& p, std::vector<double>* cumulative) {
  cumulative->assign(1, 0.0);
  for (size_t i = 1; i < p.size(); ++i) cumulative->push_back(cumulative->back() + (p[i] - p[i - 1]).norm());
  return cumulative->back();
}

void AppendCsvRow(std::string* out, const std::string& tag, double t, double x, double y, bool iso) {
  char buf[96];
  int n;
  if (iso) {
    const std::string ts = FormatIsoTimestamp(t);
    n = std::snprintf(buf, sizeof(buf), ",%s,%.3f,%.3f\n", ts.c_str(), x, y);
  } else {
    n = std::snprintf(buf, sizeof(buf), ",%.0f,%.3f,%.3f\n", std::round(t * 1000.0), x, y);
  }
  out->append(tag);
  out->append(buf, static_cast<size_t>(n));
}

// Whether the segment p q meets the box |(R(yaw)^T (x - centre))_k| <= half_k
// (Liang-Barsky clipping in the box's frame).
bool SegmentMeetsBox(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& centre, double yaw,
                     const Eigen::Vector2d& half) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const auto local = [&](const Eigen::Vector2d& x) {
    const Eigen::Vector2d d = x - centre;
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  const Eigen::Vector2d a = local(p), d = local(q) - a;
  double u0 = 0.0, u1 = 1.0;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (std::abs(a[k]) > half[k]) return false;
      continue;
    }
    double ua = (-half[k] - a[k]) / d[k], ub = (half[k] - a[k]) / d[k];
    if (ua > ub) std::swap(ua, ub);
    u0 = std::max(u0, ua);
    u1 = std::min(u1, ub);
    if (u0 > u1) return false;
  }
  return true;
}

bool InFootprint(const FacilityZone& z, const Eigen::Vector2d& p) {
  const double c = std::cos(z.yaw), s = std::sin(z.yaw);
  const Eigen::Vector2d d = p - z.centre;
  return std::abs(c * d.x() + s * d.y()) <= z.half_size.x() && std::abs(-s * d.x() + c * d.y()) <= z.half_size.y();
}

}  // namespace

std::vector<Eigen::Vector2d> SimulatedRoute(const FacilityZone& from, const FacilityZone& to, DistanceModel path) {
  return path == DistanceModel::kStraight ? std::vector<Eigen::Vector2d>{from.centre, to.centre} : StationRoute(from, to);
}

bool RouteIsFree(const FlowLayout& layout, const FacilityZone& from, const FacilityZone& to, DistanceModel path) {
  const std::vector<Eigen::Vector2d> route = SimulatedRoute(from, to, path);
  for (size_t k = 1; k < route.size(); ++k) {
    const Eigen::Vector2d &p = route[k - 1], &q = route[k];
    if ((q - p).norm() < 1e-9) continue;
    for (const FacilityZone& z : layout.zones) {
      // A leg may leave or enter the footprint it starts or ends in (the work point is inside it).
      if (InFootprint(z, p) || InFootprint(z, q)) continue;
      if (SegmentMeetsBox(p, q, z.centre, z.yaw, z.half_size)) return false;
    }
    for (const Column& c : layout.hall.columns) {
      if (SegmentMeetsBox(p, q, c.centre, 0.0, 0.5 * c.size)) return false;
    }
  }
  return true;
}

Status TraceSimOptions::Check() const {
  const auto bad = [](const std::string& m) { return MakeError(ErrorCode::kInvalidArgument, "trace simulator: " + m); };
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz)) return bad("sample_rate_hz must be > 0");
  if (!(noise_sigma >= 0.0) || !std::isfinite(noise_sigma)) return bad("noise_sigma must be >= 0");
  if (!(dropouts_per_minute >= 0.0)) return bad("dropouts_per_minute must be >= 0");
  if (!(dropout_min_s >= 0.0) || !(dropout_max_s >= dropout_min_s)) return bad("need 0 <= dropout_min_s <= dropout_max_s");
  if (!(quiet_ends_s >= 0.0)) return bad("quiet_ends_s must be >= 0");
  if (!(duplicate_fraction >= 0.0 && duplicate_fraction < 0.5)) return bad("duplicate_fraction must be in [0, 0.5)");
  if (!(out_of_order_fraction >= 0.0 && out_of_order_fraction < 0.5)) {
    return bad("out_of_order_fraction must be in [0, 0.5)");
  }
  if (!(rtls_from_plant.scale > 0.0)) return bad("rtls_from_plant.scale must be > 0");
  return Status::Ok();
}

Result<SimulatedTrace> SimulateTrace(const FlowLayout& layout, const std::vector<ProductRoute>& routes,
                                     const TraceSimOptions& o) {
  PS_RETURN_IF_ERROR(o.Check());
  SimulatedTrace out;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double dt = 1.0 / o.sample_rate_hz;

  for (size_t r = 0; r < routes.size(); ++r) {
    const ProductRoute& route = routes[r];
    const std::string where = "trace simulator: route " + std::to_string(r) + " (" + route.tag + ")";
    if (route.tag.empty()) return MakeError(ErrorCode::kInvalidArgument, where + ": empty tag");
    if (route.steps.empty()) return MakeError(ErrorCode::kInvalidArgument, where + ": no steps");
    if (!(route.speed > 0.0) || !std::isfinite(route.speed)) {
      return MakeError(ErrorCode::kInvalidArgument, where + ": speed must be > 0 m/s");
    }
    std::vector<Piece> pieces;
    double t = route.start_time;
    const int tag_index = static_cast<int>(out.tags.size());
    out.tags.push_back(route.tag);
    for (size_t k = 0; k < route.steps.size(); ++k) {
      const RouteStep& step = route.steps[k];
      const int zi = layout.FindZone(step.facility_id);
      if (zi < 0) {
        return MakeError(ErrorCode::kNotFound, where + ": steps[" + std::to_string(k) + "]: facility '" +
                                                   step.facility_id + "' has no zone in the layout");
      }
      if (!(step.dwell_s > 0.0)) {
        return MakeError(ErrorCode::kInvalidArgument, where + ": steps[" + std::to_string(k) + "]: dwell_s must be > 0");
      }
      const FacilityZone& z = layout.zones[static_cast<size_t>(zi)];
      if (k > 0) {
        const int prev = layout.FindZone(route.steps[k - 1].facility_id);
        if (prev == zi) {
          return MakeError(ErrorCode::kInvalidArgument,
                           where + ": steps[" + std::to_string(k) + "]: the same facility twice in a row");
        }
        const FacilityZone& from = layout.zones[static_cast<size_t>(prev)];
        Piece move;
        move.points = SimulatedRoute(from, z, route.path);
        const double length = PathLength(move.points, &move.cumulative);
        move.speed = route.speed;
        move.t0 = t;
        move.t1 = t + length / route.speed;
        out.transports.push_back({route.tag, from.id, z.id, move.t0, move.t1, length, route.speed});
        t = move.t1;
        pieces.push_back(std::move(move));
      }
      Piece stay;
      stay.points = {z.centre};
      stay.t0 = t;
      stay.t1 = t + step.dwell_s;
      out.visits.push_back({route.tag, z.id, stay.t0, stay.t1});
      t = stay.t1;
      pieces.push_back(std::move(stay));
    }
    const double end = t;
    // Drop-out intervals.
    std::vector<std::pair<double, double>> gaps;
    if (o.dropouts_per_minute > 0.0) {
      std::exponential_distribution<double> next(o.dropouts_per_minute / 60.0);
      double g = route.start_time + o.quiet_ends_s + next(rng);
      while (true) {
        const double len = o.dropout_min_s + (o.dropout_max_s - o.dropout_min_s) * unit(rng);
        if (g + len > end - o.quiet_ends_s) break;
        gaps.emplace_back(g, g + len);
        g += len + next(rng);
      }
    }
    size_t piece = 0, gap = 0;
    for (int64_t i = 0;; ++i) {
      const double ts = route.start_time + static_cast<double>(i) * dt;
      if (ts > end) break;
      while (gap < gaps.size() && gaps[gap].second < ts) ++gap;
      if (gap < gaps.size() && gaps[gap].first <= ts) continue;
      while (piece + 1 < pieces.size() && pieces[piece].t1 < ts) ++piece;
      const Eigen::Vector2d p = pieces[piece].At(ts) + o.noise_sigma * Eigen::Vector2d(noise(rng), noise(rng));
      const Eigen::Vector2d q = o.rtls_from_plant * p;
      out.rows.push_back({tag_index, ts, q.x(), q.y()});
    }
  }
  std::stable_sort(out.rows.begin(), out.rows.end(), [](const SimRow& a, const SimRow& b) { return a.t < b.t; });

  // Out-of-order rows: row i moved behind the next row of its tag; moves never overlap.
  size_t last_end = 0;
  for (size_t i = 0; i < out.rows.size(); ++i) {
    if (i < last_end || unit(rng) >= o.out_of_order_fraction) continue;
    size_t j = i + 1;
    while (j < out.rows.size() && j < i + 200 && out.rows[j].tag != out.rows[i].tag) ++j;
    if (j >= out.rows.size() || out.rows[j].tag != out.rows[i].tag) continue;
    std::rotate(out.rows.begin() + static_cast<std::ptrdiff_t>(i), out.rows.begin() + static_cast<std::ptrdiff_t>(i + 1),
                out.rows.begin() + static_cast<std::ptrdiff_t>(j + 1));
    ++out.out_of_order;
    last_end = j + 1;
  }
  if (o.duplicate_fraction > 0.0) {
    std::vector<SimRow> rows;
    rows.reserve(out.rows.size() + out.rows.size() / 50 + 16);
    for (const SimRow& row : out.rows) {
      rows.push_back(row);
      if (unit(rng) < o.duplicate_fraction) {
        rows.push_back(row);
        ++out.duplicates;
      }
    }
    out.rows = std::move(rows);
  }
  return out;
}

std::vector<ProductRoute> MakeRandomRoutes(const FlowLayout& layout, int products, int steps, double start_time,
                                           double stagger_s, double min_dwell_s, double max_dwell_s, unsigned seed,
                                           std::optional<DistanceModel> path) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ProductRoute> routes;
  std::vector<size_t> order(layout.zones.size());
  for (int p = 0; p < products; ++p) {
    ProductRoute r;
    char name[32];
    std::snprintf(name, sizeof(name), "P%03d", p + 1);
    r.tag = name;
    r.start_time = start_time + stagger_s * p;
    r.speed = 0.6 + 0.6 * unit(rng);
    r.path = path ? *path : p % 2 == 0 ? DistanceModel::kStationRoute : DistanceModel::kStraight;
    std::iota(order.begin(), order.end(), size_t{0});
    std::shuffle(order.begin(), order.end(), rng);
    // order[0] first; then, while steps are left, a random one of the facilities not
    // yet visited that a free route leads to from the current one.
    const size_t n = std::min(order.size(), static_cast<size_t>(std::max(steps, 1)));
    size_t visited = 1;  // order[0, visited) is the route so far
    while (true) {
      r.steps.push_back({layout.zones[order[visited - 1]].id, min_dwell_s + (max_dwell_s - min_dwell_s) * unit(rng)});
      if (visited == n) break;
      const FacilityZone& here = layout.zones[order[visited - 1]];
      std::vector<size_t> free;
      for (size_t k = visited; k < order.size(); ++k) {
        if (RouteIsFree(layout, here, layout.zones[order[k]], r.path)) free.push_back(k);
      }
      if (free.empty()) break;
      const size_t pick = free[std::min(free.size() - 1, static_cast<size_t>(unit(rng) * static_cast<double>(free.size())))];
      std::swap(order[visited], order[pick]);
      ++visited;
    }
    routes.push_back(std::move(r));
  }
  return routes;
}

std::string SimulatedTraceToCsv(const SimulatedTrace& trace, bool iso_time) {
  std::string out = "tag_id,timestamp,x,y\n";
  out.reserve(trace.rows.size() * (iso_time ? 48 : 36) + 32);
  for (const SimRow& r : trace.rows) {
    AppendCsvRow(&out, trace.tags[static_cast<size_t>(r.tag)], r.t, r.x, r.y, iso_time);
  }
  return out;
}

std::string SimulatedTraceToQuuppaJson(const SimulatedTrace& trace) {
  std::string out;
  char buf[160];
  for (const SimRow& r : trace.rows) {
    const int n = std::snprintf(buf, sizeof(buf), "{\"tagId\":\"%s\",\"location\":[%.3f,%.3f,1.0],\"locationTS\":%.0f}\n",
                                trace.tags[static_cast<size_t>(r.tag)].c_str(), r.x, r.y, std::round(r.t * 1000.0));
    out.append(buf, static_cast<size_t>(n));
  }
  return out;
}

std::string SimulationTruthToCsv(const SimulatedTrace& trace) {
  std::string out = "kind,tag_id,facility_or_from,to,start,end,duration_s,length_m,speed_m_s\n";
  char buf[256];
  for (const TrueVisit& v : trace.visits) {
    std::snprintf(buf, sizeof(buf), "visit,%s,%s,,%s,%s,%.3f,,\n", v.tag.c_str(), v.facility_id.c_str(),
                  FormatIsoTimestamp(v.start).c_str(), FormatIsoTimestamp(v.end).c_str(), v.end - v.start);
    out += buf;
  }
  for (const TrueTransport& t : trace.transports) {
    std::snprintf(buf, sizeof(buf), "transport,%s,%s,%s,%s,%s,%.3f,%.3f,%.4f\n", t.tag.c_str(), t.from_id.c_str(),
                  t.to_id.c_str(), FormatIsoTimestamp(t.start).c_str(), FormatIsoTimestamp(t.end).c_str(),
                  t.end - t.start, t.length, t.speed);
    out += buf;
  }
  return out;
}

}  // namespace plantshadow
