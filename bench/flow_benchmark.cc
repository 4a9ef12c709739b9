// Flow analysis benchmark.
//  * ideal (issue 7): ~1 million RTLS samples of the project's ideal motion model
//    (stand at the work point, constant speed, sigma 7 cm) on the learning-factory
//    layout, imported from an in-memory CSV and analysed in <= 2 s wall and <= 500 MB
//    peak; checked against the truth first (every visit, none invented, dwell and
//    transport within 2 s; speeds on hops >= 7 m reported).
//  * real (issue 18): carriers that accelerate (0.3-1.0 m/s^2 trapezoids), stand
//    anywhere in the central 70 % of a footprint or at an AMR station, pass along
//    other facilities (some pausing there), seen with UWB noise, +-10 % sample
//    jitter, 2-10 s drop-outs, 1-3 m multipath bursts and truncated first/last
//    visits; 3 seeds per condition, from two generators: the project's simulator
//    (trace_sim.h, piecewise analytic profiles) and an independent one written
//    here (a time-stepped speed controller, straight legs, Markov drop-outs,
//    different random streams). Floors (issue 18): at sigma 0.2 m / 2 Hz >= 98 %
//    of visits found, 0 invented, >= 95 % of dwell and transport times within 2 s,
//    >= 90 % of speeds on hops >= 5 m within 5 %, truncated visits flagged,
//    utilisation within 2 percentage points; at sigma 0.3 m / 10 Hz >= 90 % of
//    dwells within 5 s.
//   flow_benchmark [--mode ideal|real|all] [--samples N] [--json FILE] [--list N] [--seeds N]
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "plantshadow/flow/flow_analysis.h"
#include "plantshadow/flow/flow_truth.h"
#include "plantshadow/flow/trace_sim.h"
#include "plantshadow/plant/scenarios.h"

using namespace plantshadow;

namespace {

constexpr double kStart = 1765540800.0;

// ---------------------------------------------------------------------------
// The independent generator. Deliberately not trace_sim.cc's code path: the
// carrier is integrated in 10 ms steps by a speed controller (accelerate to the
// cruise speed, brake when the distance left is <= v^2 / 2a), legs are straight
// lines between stand points (facility pairs without a free straight line are
// not chained), drop-outs are a two-state Markov chain, noise and multipath come
// from a different random engine (ranlux48), timestamps from a drifting clock.
struct KinematicOptions {
  unsigned seed = 1;
  int products = 30, steps = 6;
  double sigma = 0.2, rate_hz = 2.0, jitter = 0.1;
  double dropout_rate_per_min = 0.5, dropout_min_s = 2.0, dropout_max_s = 10.0;
  double multipath_per_min = 0.5;
};

struct Kinematic {
  std::ranlux48 rng;
  explicit Kinematic(unsigned seed) : rng(seed * 7919u + 13u) {}
  double U(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  double N() { return std::normal_distribution<double>(0.0, 1.0)(rng); }
};

Eigen::Vector2d KinematicStand(const FacilityZone& z, Kinematic* k) {
  if (k->U(0, 1) < 0.3 && (z.in_station - z.centre).norm() > 1e-6) return z.in_station;
  const double c = std::cos(z.yaw), s = std::sin(z.yaw);
  const double lx = k->U(-0.35, 0.35) * 2.0 * z.half_size.x(), ly = k->U(-0.35, 0.35) * 2.0 * z.half_size.y();
  return z.centre + Eigen::Vector2d(c * lx - s * ly, s * lx + c * ly);
}

// Truth positions at 10 ms steps for one product; visits and transports into *sim.
std::vector<std::pair<double, Eigen::Vector2d>> KinematicTruth(const FlowLayout& layout, const std::string& tag,
                                                               double t0, int steps, Kinematic* k,
                                                               SimulatedTrace* sim) {
  constexpr double kDt = 0.01;
  std::vector<std::pair<double, Eigen::Vector2d>> path;
  const double vmax = k->U(0.6, 1.2), acc = k->U(0.3, 1.0);
  std::vector<size_t> order(layout.zones.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), k->rng);
  size_t here = order[0];
  Eigen::Vector2d p = KinematicStand(layout.zones[here], k);
  double t = t0;
  std::vector<bool> used(layout.zones.size(), false);
  used[here] = true;
  for (int step = 0; step < steps; ++step) {
    const double dwell = k->U(30.0, 240.0);
    sim->visits.push_back({tag, layout.zones[here].id, t, t + dwell});
    for (double u = 0.0; u < dwell; u += kDt) path.emplace_back(t + u, p);
    t += dwell;
    if (step + 1 == steps) break;
    // Next facility: the first unused one with a free straight line from p.
    std::optional<size_t> next;
    Eigen::Vector2d q;
    for (size_t c : order) {
      if (used[c]) continue;
      const Eigen::Vector2d cand = KinematicStand(layout.zones[c], k);
      if (RouteIsFreePath(layout, {p, cand})) {
        next = c;
        q = cand;
        break;
      }
    }
    if (!next) break;
    const double L = (q - p).norm();
    const Eigen::Vector2d dir = (q - p) / L;
    double s = 0.0, v = 0.0;
    const double start = t;
    while (s < L) {
      const double left = L - s;
      if (v * v / (2.0 * acc) >= left) {
        v = std::max(v - acc * kDt, 0.0);
        if (v == 0.0) break;  // stopped at the end within a step
      } else {
        v = std::min(v + acc * kDt, vmax);
      }
      s = std::min(L, s + v * kDt);
      t += kDt;
      path.emplace_back(t, p + s * dir);
    }
    sim->transports.push_back({tag, layout.zones[here].id, layout.zones[*next].id, start, t, L, L / (t - start)});
    p = q;
    here = *next;
    used[here] = true;
  }
  return path;
}

SimulatedTrace KinematicTrace(const FlowLayout& layout, const KinematicOptions& o) {
  SimulatedTrace sim;
  Kinematic k(o.seed);
  for (int i = 0; i < o.products; ++i) {
    const std::string tag = "K" + std::to_string(100 + i);
    const size_t first_visit = sim.visits.size();
    const auto truth = KinematicTruth(layout, tag, kStart + 25.0 * i, o.steps, &k, &sim);
    if (truth.empty()) continue;
    const int index = static_cast<int>(sim.tags.size());
    sim.tags.push_back(tag);
    // The tag reports from inside its first visit until inside its last (both truncated).
    TrueVisit& first = sim.visits[first_visit];
    const double begin = first.start + k.U(0.2, 0.8) * (first.end - first.start);
    first.start_truncated = true;
    TrueVisit& last = sim.visits.back();
    last.end_truncated = true;
    const double finish = last.start + k.U(0.3, 0.7) * (last.end - last.start);
    const double clock_drift = 1.0 + k.U(-2e-5, 2e-5);
    bool in_dropout = false;
    int burst = 0;
    Eigen::Vector2d burst_offset = Eigen::Vector2d::Zero();
    size_t j = 0;
    for (double ts = begin; ts < finish; ts += (1.0 + k.U(-o.jitter, o.jitter)) / o.rate_hz) {
      const double dt = 1.0 / o.rate_hz;
      // Drop-outs: enter with the Poisson rate, leave with the rate of a 2-10 s mean gap.
      if (!in_dropout && k.U(0, 1) < o.dropout_rate_per_min / 60.0 * dt) in_dropout = true;
      else if (in_dropout && k.U(0, 1) < dt / k.U(o.dropout_min_s, o.dropout_max_s)) in_dropout = false;
      if (in_dropout) continue;
      while (j + 1 < truth.size() && truth[j + 1].first <= ts) ++j;
      Eigen::Vector2d pos = j + 1 < truth.size() ? truth[j].second : truth.back().second;
      if (ts > truth.back().first) pos = truth.back().second;
      pos += o.sigma * Eigen::Vector2d(k.N(), k.N());
      if (burst == 0 && k.U(0, 1) < o.multipath_per_min / 60.0 * dt) {
        const double r = k.U(1.0, 3.0), phi = k.U(0.0, 2.0 * M_PI);
        burst_offset = r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
        burst = 1 + static_cast<int>(k.U(0, 3));
      }
      if (burst > 0) {
        pos += burst_offset;
        --burst;
        ++sim.multipath;
      }
      sim.rows.push_back({index, kStart + (ts - kStart) * clock_drift, pos.x(), pos.y()});
    }
  }
  std::stable_sort(sim.rows.begin(), sim.rows.end(), [](const SimRow& a, const SimRow& b) { return a.t < b.t; });
  return sim;
}

// ---------------------------------------------------------------------------
struct Condition {
  std::string name;
  bool kinematic = false;
  double sigma = 0.2, rate_hz = 2.0;
  bool real_noise = true;  // jitter, drop-outs, multipath, truncated ends
};

struct Tally {
  int true_visits = 0, matched = 0, invented = 0, dwell_ok = 0, dwell_ok_5s = 0;
  int transports = 0, transport_ok = 0, long_hops = 0, long_ok = 0;
  int truncated = 0, truncated_flagged = 0;
  double worst_util = 0.0;
  int64_t samples = 0;
  double seconds = 0.0;
};

double Pct(int a, int b) { return b > 0 ? 100.0 * a / b : 100.0; }

double MedianOf(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// --diagnose: where the speed, transport and utilisation errors come from.
void Diagnose(const std::string& name, const std::vector<TransportMatch>& m,
              const std::vector<UtilisationMatch>& util) {
  std::vector<double> start, end, length, duration;
  int hops = 0, ok = 0, ok_true_time = 0, ok_true_length = 0, len_ok = 0, dur_ok = 0, late2 = 0, start2 = 0, end2 = 0;
  for (const TransportMatch& x : m) {
    const bool late = std::abs(x.found_duration - x.true_duration) > 2.0;
    late2 += late;
    start2 += late && std::abs(x.start_error) > 1.0;
    end2 += late && std::abs(x.end_error) > 1.0;
    if (x.true_length < 5.0 || !x.speed_known) continue;
    ++hops;
    start.push_back(x.start_error);
    end.push_back(x.end_error);
    length.push_back(x.found_length / x.true_length - 1.0);
    duration.push_back(x.found_duration / x.true_duration - 1.0);
    ok += std::abs(x.found_speed / x.true_speed - 1.0) <= 0.05;
    ok_true_time += std::abs(x.found_length / x.true_duration / x.true_speed - 1.0) <= 0.05;
    ok_true_length += std::abs(x.true_length / x.found_duration / x.true_speed - 1.0) <= 0.05;
    len_ok += std::abs(length.back()) <= 0.025;
    dur_ok += std::abs(duration.back()) <= 0.025;
  }
  std::vector<double> abs_start, abs_end, abs_len;
  for (double v : start) abs_start.push_back(std::abs(v));
  for (double v : end) abs_end.push_back(std::abs(v));
  for (double v : length) abs_len.push_back(std::abs(v));
  std::printf("    [%s] hops >= 5 m with a speed: %d; speed ok %d; ok with the true times %d, with the true length %d\n",
              name.c_str(), hops, ok, ok_true_time, ok_true_length);
  std::printf("      start error median %+.2f s (|.| %.2f), end %+.2f s (|.| %.2f); length %+.2f %% (|.| %.2f %%), "
              "length within 2.5 %%: %d, duration within 2.5 %%: %d\n",
              MedianOf(start), MedianOf(abs_start), MedianOf(end), MedianOf(abs_end), 100.0 * MedianOf(length),
              100.0 * MedianOf(abs_len), len_ok, dur_ok);
  std::printf("      transports > 2 s off: %d (start > 1 s off: %d, end > 1 s off: %d)\n", late2, start2, end2);
  for (const UtilisationMatch& u : util) {
    if (std::abs(u.found - u.truth) > 0.02) {
      std::printf("      utilisation %s: %.1f %% found (%d visits), %.1f %% true (%d visits)\n", u.id.c_str(),
                  100.0 * u.found, u.found_visits, 100.0 * u.truth, u.true_visits);
    }
  }
}
bool g_diagnose = false;

SimulatedTrace MakeTrace(const FlowLayout& layout, const Condition& c, unsigned seed) {
  if (c.kinematic) {
    KinematicOptions k;
    k.seed = seed;
    k.sigma = c.sigma;
    k.rate_hz = c.rate_hz;
    return KinematicTrace(layout, k);
  }
  RealisticRouteOptions r;
  r.seed = seed;
  r.products = 30;
  r.steps = 6;
  TraceSimOptions o;
  o.seed = seed + 1000;
  o.noise_sigma = c.sigma;
  o.sample_rate_hz = c.rate_hz;
  o.duplicate_fraction = 0.0;
  o.out_of_order_fraction = 0.0;
  if (c.real_noise) {
    o.jitter_fraction = 0.1;
    o.dropouts_per_minute = 0.5;
    o.dropout_min_s = 2.0;
    o.dropout_max_s = 10.0;
    o.multipath_per_minute = 0.5;
    o.truncate_ends = true;
  } else {
    o.dropouts_per_minute = 0.0;
  }
  return SimulateTrace(layout, MakeRealisticRoutes(layout, r), o).value();
}

FlowOptions g_options;  // the analysis options of every run (flags below)
MotionModel g_real = MotionModel::kReal;  // the model of the real-motion runs
bool g_distance_given = false;
std::string g_ideal_model = "constant";

Tally RunCondition(const FlowLayout& layout, const Condition& c, int seeds, int list) {
  Tally t;
  std::vector<TransportMatch> matches;
  for (int seed = 1; seed <= seeds; ++seed) {
    const SimulatedTrace sim = MakeTrace(layout, c, static_cast<unsigned>(seed));
    const std::string csv = SimulatedTraceToCsv(sim, false);
    const auto t0 = std::chrono::steady_clock::now();
    Result<RtlsTrace> trace = ParseRtlsCsv(csv, c.name + ".csv", {});
    FlowOptions options = g_options;
    options.motion = g_real;
    if (g_real == MotionModel::kReal && !g_distance_given) options.speed_distance = DistanceModel::kPath;
    Result<FlowResult> flow = trace.ok() ? AnalyzeFlow(*trace, layout, options) : Result<FlowResult>(trace.error());
    t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!flow.ok()) {
      std::cerr << c.name << " seed " << seed << ": " << flow.error().ToString() << "\n";
      continue;
    }
    const TruthComparison r = CompareWithTruth(*flow, TruthOf(sim), {});
    t.samples += trace->SampleCount();
    t.true_visits += r.true_visits;
    t.matched += r.matched_visits;
    t.invented += r.invented_visits;
    t.dwell_ok += r.matched_visits - r.dwell_over;
    t.dwell_ok_5s += r.dwell_within_wide;
    t.transports += r.true_transports;
    t.transport_ok += r.matched_transports - r.transport_over;
    t.long_hops += r.long_hops;
    t.long_ok += r.long_hop_speed_ok;
    t.truncated += r.true_truncated;
    t.truncated_flagged += r.truncation_found;
    t.worst_util = std::max(t.worst_util, r.worst_utilisation_error);
    matches.insert(matches.end(), r.transport_matches.begin(), r.transport_matches.end());
    if (g_diagnose) Diagnose(c.name + " seed " + std::to_string(seed), {}, r.utilisation);
    for (int i = 0; i < list && i < static_cast<int>(r.problems.size()); ++i) {
      std::printf("    [%s seed %d] %s\n", c.name.c_str(), seed, r.problems[static_cast<size_t>(i)].c_str());
    }
  }
  if (g_diagnose) Diagnose(c.name, matches, {});
  return t;
}

nlohmann::json RunReal(const FlowLayout& layout, int seeds, int list, bool* floors) {
  const std::vector<Condition> conditions = {
      {"sim sigma 0.1 2 Hz clean", false, 0.1, 2.0, false},
      {"sim sigma 0.2 2 Hz real", false, 0.2, 2.0, true},
      {"sim sigma 0.3 10 Hz real", false, 0.3, 10.0, true},
      {"kinematic sigma 0.2 2 Hz real", true, 0.2, 2.0, true},
      {"kinematic sigma 0.3 10 Hz real", true, 0.3, 10.0, true},
  };
  std::printf("real motion, %d seeds per condition (visits found counts matched true visits)\n", seeds);
  std::printf("  %-32s %9s %8s %7s %7s %7s %9s %9s %8s %7s\n", "condition", "visits", "invented", "dwell2s",
              "dwell5s", "trans2s", "speed5%", "truncated", "util pp", "s");
  nlohmann::json out = nlohmann::json::array();
  for (const Condition& c : conditions) {
    const Tally t = RunCondition(layout, c, seeds, list);
    std::printf("  %-32s %4d/%-4d %8d %6.1f%% %6.1f%% %6.1f%% %4d/%-4d %4d/%-4d %8.2f %7.2f\n", c.name.c_str(),
                t.matched, t.true_visits, t.invented, Pct(t.dwell_ok, t.matched), Pct(t.dwell_ok_5s, t.matched),
                Pct(t.transport_ok, t.transports), t.long_ok, t.long_hops, t.truncated_flagged, t.truncated,
                100.0 * t.worst_util, t.seconds);
    const bool sigma02 = c.sigma == 0.2, sigma03 = c.sigma == 0.3;
    bool ok = true;
    if (sigma02) {
      ok = Pct(t.matched, t.true_visits) >= 98.0 && t.invented == 0 && Pct(t.dwell_ok, t.matched) >= 95.0 &&
           Pct(t.transport_ok, t.transports) >= 95.0 && Pct(t.long_ok, t.long_hops) >= 90.0 &&
           t.truncated_flagged == t.truncated && t.worst_util <= 0.02;
    }
    if (sigma03) ok = t.matched > 0 && Pct(t.dwell_ok_5s, t.matched) >= 90.0;
    *floors = *floors && ok;
    out.push_back({{"condition", c.name},
                   {"true_visits", t.true_visits},
                   {"visits_found", t.matched},
                   {"invented", t.invented},
                   {"dwell_within_2s_pct", Pct(t.dwell_ok, t.matched)},
                   {"dwell_within_5s_pct", Pct(t.dwell_ok_5s, t.matched)},
                   {"transport_within_2s_pct", Pct(t.transport_ok, t.transports)},
                   {"long_hops", t.long_hops},
                   {"long_hop_speed_within_5pct", Pct(t.long_ok, t.long_hops)},
                   {"truncated", t.truncated},
                   {"truncated_flagged", t.truncated_flagged},
                   {"worst_utilisation_error_pp", 100.0 * t.worst_util},
                   {"samples", t.samples},
                   {"floors_met", ok}});
  }
  return out;
}

// ---------------------------------------------------------------------------
nlohmann::json RunIdeal(const FlowLayout& layout, int64_t target, int list, bool* floors) {
  // Each product: 20 facilities, dwell 100..300 s, at 2 Hz about 7000 samples
  // (drop-outs included); the count is scaled up until the trace has `target`.
  TraceSimOptions sim_options;
  sim_options.seed = 42;
  sim_options.noise_sigma = 0.07;
  int products = std::max<int>(1, static_cast<int>(target / 7000));
  SimulatedTrace sim;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const std::vector<ProductRoute> routes =
        MakeRandomRoutes(layout, products, 20, kStart, 7.0, 100.0, 300.0, 42, DistanceModel::kStationRoute);
    sim = SimulateTrace(layout, routes, sim_options).value();
    const auto n = static_cast<int64_t>(sim.rows.size());
    if (n >= target) break;
    products = static_cast<int>(std::ceil(products * 1.02 * static_cast<double>(target) /
                                          static_cast<double>(std::max<int64_t>(n, 1))));
  }
  const std::string csv = SimulatedTraceToCsv(sim, true);
  const auto t0 = std::chrono::steady_clock::now();
  Result<RtlsTrace> trace = ParseRtlsCsv(csv, "memory.csv", {});
  const auto t1 = std::chrono::steady_clock::now();
  if (!trace.ok()) {
    std::cerr << trace.error().ToString() << "\n";
    *floors = false;
    return {};
  }
  FlowOptions ideal_options = g_options;
  ideal_options.motion = g_ideal_model == "real" ? MotionModel::kReal : MotionModel::kConstantSpeed;
  Result<FlowResult> flow = AnalyzeFlow(*trace, layout, ideal_options);
  const auto t2 = std::chrono::steady_clock::now();
  if (!flow.ok()) {
    std::cerr << flow.error().ToString() << "\n";
    *floors = false;
    return {};
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double import_s = std::chrono::duration<double>(t1 - t0).count();
  const double analysis_s = std::chrono::duration<double>(t2 - t1).count();
  const double peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  TruthTolerances tol;
  tol.long_hop_m = 7.0;
  const TruthComparison truth = CompareWithTruth(*flow, TruthOf(sim), tol);
  const bool correct = truth.missing_visits == 0 && truth.invented_visits == 0 && truth.dwell_over == 0 &&
                       truth.transport_over == 0;
  const bool ok = correct && import_s + analysis_s <= 2.0 && peak_mb <= 500.0;
  *floors = *floors && ok;
  std::printf("ideal model: %lld samples (%d products, %zu visits, %zu transports)\n",
              static_cast<long long>(trace->SampleCount()), products, sim.visits.size(), sim.transports.size());
  std::printf("  import %.3f s + analysis %.3f s = %.3f s wall (floor 2 s), peak RSS %.0f MB (floor 500 MB)\n",
              import_s, analysis_s, import_s + analysis_s, peak_mb);
  std::printf(
      "  truth: %d missing, %d invented, worst dwell error %.2f s (%d > 2 s), transport %.2f s (%d > 2 s), "
      "speed %.2f %% (%d > 5 %%); hops >= 7 m: %d of %d within 5 %%\n",
      truth.missing_visits, truth.invented_visits, truth.worst_dwell_error, truth.dwell_over,
      truth.worst_transport_error, truth.transport_over, 100.0 * truth.worst_speed_error, truth.speed_over,
      truth.long_hop_speed_ok, truth.long_hops);
  for (int i = 0; i < list && i < static_cast<int>(truth.problems.size()); ++i) {
    std::printf("    %s\n", truth.problems[static_cast<size_t>(i)].c_str());
  }
  if (!correct) std::cerr << "flow_benchmark: the ideal result does not match the truth\n";
  return {{"samples", trace->SampleCount()},
          {"products", products},
          {"visits", sim.visits.size()},
          {"transports", sim.transports.size()},
          {"import_s", import_s},
          {"analysis_s", analysis_s},
          {"wall_s", import_s + analysis_s},
          {"peak_rss_mb", peak_mb},
          {"missing_visits", truth.missing_visits},
          {"invented_visits", truth.invented_visits},
          {"worst_dwell_error_s", truth.worst_dwell_error},
          {"worst_transport_error_s", truth.worst_transport_error},
          {"worst_speed_error", truth.worst_speed_error},
          {"speed_over_5pct", truth.speed_over},
          {"long_hops", truth.long_hops},
          {"long_hop_speed_within_5pct", truth.long_hop_speed_ok},
          {"correct", correct},
          {"floors_met", ok}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flow benchmark"};
  int64_t target = 1000000;
  std::string json_path, mode = "all";
  int list = 0, seeds = 3;
  app.add_option("--mode", mode, "ideal, real or all")->check(CLI::IsMember({"ideal", "real", "all"}))
      ->capture_default_str();
  app.add_option("--samples", target, "Approximate number of RTLS samples of the ideal run")->capture_default_str();
  app.add_option("--seeds", seeds, "Seeds per real condition")->capture_default_str();
  app.add_option("--list", list, "Print the first N problems per run");
  app.add_option("--json", json_path, "Write the figures as JSON");
  app.add_flag("--diagnose", g_diagnose, "Print where the speed, transport and utilisation errors come from");
  bool no_whole = false, no_refine = false, asymmetric = false, no_shared = false;
  std::string distance = "stations", real_model = "real";
  app.add_option("--real-model", real_model, "Motion model of the real runs: real or constant")->capture_default_str();
  app.add_option("--ideal-model", g_ideal_model, "Motion model of the ideal run: constant or real")->capture_default_str();
  app.add_flag("--no-whole", no_whole, "End fits only (no whole-move fit)");
  app.add_flag("--no-refine", no_refine, "No corner refinement");
  app.add_flag("--no-shared-accel", no_shared, "One acceleration per move (no shared per-track acceleration)");
  app.add_flag("--asymmetric", asymmetric, "Separate ramp times for acceleration and braking");
  app.add_option("--distance", distance, "path, stations or straight")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  g_options.move_fit.whole_move = !no_whole;
  g_options.move_fit.refine_corners = !no_refine;
  g_options.move_fit.symmetric_ramps = !asymmetric;
  g_options.move_fit.shared_accel = !no_shared;
  g_real = real_model == "constant" ? MotionModel::kConstantSpeed : MotionModel::kReal;
  g_distance_given = app.count("--distance") > 0;
  g_options.speed_distance = distance == "stations"   ? DistanceModel::kStationRoute
                             : distance == "straight" ? DistanceModel::kStraight
                                                      : DistanceModel::kPath;

  const Plant plant = LoadScenario("learning-factory").value();
  const FlowLayout layout = BuildFlowLayoutFromPoses(plant, plant.simulation->plant_from_facility, 0.3).value();
  bool floors = true;
  nlohmann::json j = {{"benchmark", "flow"}};
  if (mode != "real") j["ideal"] = RunIdeal(layout, target, list, &floors);
  if (mode != "ideal") j["real"] = RunReal(layout, seeds, list, &floors);
  j["floors_met"] = floors;
  if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
  return floors ? 0 : 1;
}
