// Flow analysis benchmark (issue 7 floors): ~1 million RTLS samples on the
// learning-factory layout, imported from an in-memory CSV and analysed, in
// <= 2 s wall and <= 500 MB peak (getrusage ru_maxrss). Before it reports, it
// checks the result against the simulator's truth: every visit found, none
// invented, dwell and transport times within +-2 s, speeds within +-5 %.
//   flow_benchmark [--samples N] [--json FILE]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "plantshadow/flow/flow_analysis.h"
#include "plantshadow/flow/trace_sim.h"
#include "plantshadow/plant/scenarios.h"

using namespace plantshadow;

int main(int argc, char** argv) {
  CLI::App app{"flow benchmark"};
  int64_t target = 1000000;
  std::string json_path;
  app.add_option("--samples", target, "Approximate number of RTLS samples");
  app.add_option("--json", json_path, "Write the figures as JSON");
  CLI11_PARSE(app, argc, argv);

  const Plant plant = LoadScenario("learning-factory").value();
  std::map<std::string, PlanarPose> poses = plant.simulation->plant_from_facility;
  const FlowLayout layout = BuildFlowLayoutFromPoses(plant, poses, 0.3).value();
  // Each product: 20 facilities, dwell 100..300 s, at 2 Hz about 8500 samples.
  const int products = std::max<int>(1, static_cast<int>(target / 8500));
  std::vector<ProductRoute> routes = MakeRandomRoutes(layout, products, 20, 1765540800.0, 7.0, 100.0, 300.0, 42);
  for (ProductRoute& r : routes) r.path = DistanceModel::kStationRoute;
  TraceSimOptions sim_options;
  sim_options.seed = 42;
  sim_options.noise_sigma = 0.07;
  const SimulatedTrace sim = SimulateTrace(layout, routes, sim_options).value();
  const std::string csv = SimulatedTraceToCsv(sim, true);

  const auto t0 = std::chrono::steady_clock::now();
  Result<RtlsTrace> trace = ParseRtlsCsv(csv, "memory.csv", {});
  const auto t1 = std::chrono::steady_clock::now();
  if (!trace.ok()) {
    std::cerr << trace.error().ToString() << "\n";
    return 1;
  }
  Result<FlowResult> flow = AnalyzeFlow(*trace, layout, {});
  const auto t2 = std::chrono::steady_clock::now();
  if (!flow.ok()) {
    std::cerr << flow.error().ToString() << "\n";
    return 1;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double import_s = std::chrono::duration<double>(t1 - t0).count();
  const double analysis_s = std::chrono::duration<double>(t2 - t1).count();
  const double peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;

  // Check against the truth (simulator order: visits and transports per product, in route order).
  int missing = 0, invented = 0, dwell_bad = 0, transport_bad = 0, speed_bad = 0;
  double worst_dwell = 0.0, worst_transport = 0.0, worst_speed = 0.0;
  size_t tv = 0, tt = 0;
  for (const ProductFlow& p : flow->products) {
    size_t n_true = 0;
    while (tv + n_true < sim.visits.size() && sim.visits[tv + n_true].tag == p.tag) ++n_true;
    if (n_true != p.visits.size()) {
      missing += static_cast<int>(n_true > p.visits.size() ? n_true - p.visits.size() : 0);
      invented += static_cast<int>(p.visits.size() > n_true ? p.visits.size() - n_true : 0);
      tv += n_true;
      tt += n_true > 0 ? n_true - 1 : 0;
      continue;
    }
    for (const Visit& v : p.visits) {
      const TrueVisit& t = sim.visits[tv++];
      if (t.facility_id != v.facility_id) ++invented;
      const double e = std::abs(v.Dwell() - (t.end - t.start));
      worst_dwell = std::max(worst_dwell, e);
      dwell_bad += e > 2.0;
    }
    for (const Transport& x : p.transports) {
      const TrueTransport& t = sim.transports[tt++];
      const double e = std::abs(x.Duration() - (t.end - t.start));
      const double es = std::abs(x.speed / t.speed - 1.0);
      worst_transport = std::max(worst_transport, e);
      worst_speed = std::max(worst_speed, es);
      transport_bad += e > 2.0;
      speed_bad += es > 0.05;
    }
  }
  const bool correct = missing == 0 && invented == 0 && dwell_bad == 0 && transport_bad == 0 && speed_bad == 0;
  const bool floors = import_s + analysis_s <= 2.0 && peak_mb <= 500.0;
  std::printf("flow_benchmark: %lld samples (%d products, %zu visits, %zu transports)\n",
              static_cast<long long>(trace->SampleCount()), products, sim.visits.size(), sim.transports.size());
  std::printf("  import %.3f s + analysis %.3f s = %.3f s wall (floor 2 s), peak RSS %.0f MB (floor 500 MB)\n", import_s,
              analysis_s, import_s + analysis_s, peak_mb);
  std::printf("  truth: %d missing, %d invented, worst dwell error %.2f s (%d > 2 s), transport %.2f s (%d > 2 s), "
              "speed %.2f %% (%d > 5 %%)\n",
              missing, invented, worst_dwell, dwell_bad, worst_transport, transport_bad, 100.0 * worst_speed, speed_bad);
  if (!json_path.empty()) {
    nlohmann::json j = {{"benchmark", "flow"},
                        {"samples", trace->SampleCount()},
                        {"products", products},
                        {"visits", sim.visits.size()},
                        {"transports", sim.transports.size()},
                        {"import_s", import_s},
                        {"analysis_s", analysis_s},
                        {"wall_s", import_s + analysis_s},
                        {"peak_rss_mb", peak_mb},
                        {"missing_visits", missing},
                        {"invented_visits", invented},
                        {"worst_dwell_error_s", worst_dwell},
                        {"worst_transport_error_s", worst_transport},
                        {"worst_speed_error", worst_speed},
                        {"dwell_over_2s", dwell_bad},
                        {"transport_over_2s", transport_bad},
                        {"speed_over_5pct", speed_bad},
                        {"correct", correct},
                        {"floors_met", floors}};
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  if (!correct) std::cerr << "flow_benchmark: result does not match the truth\n";
  return correct && floors ? 0 : 1;
}
