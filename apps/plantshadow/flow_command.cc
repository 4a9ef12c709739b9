// `plantshadow flow`: material-flow analysis of an RTLS trace on a captured layout
// (flow/flow_pipeline.h), and `plantshadow flow simulate`: a simulated trace with
// its truth for a plant (flow/trace_sim.h), e.g. the shipped sample:
//   plantshadow flow simulate --scenario learning-factory
//     --trace scenarios/rtls/learning-factory.csv --truth scenarios/rtls/learning-factory-truth.csv
// (one line; scenarios/rtls/make-sample.sh runs it).
#include <chrono>
#include <iostream>
#include <memory>

#include "command.h"
#include "plantshadow/core/atomic_file.h"
#include "plantshadow/flow/flow_pipeline.h"
#include "plantshadow/flow/trace_sim.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/model/shadow.h"

namespace plantshadow::cli {
namespace {

struct FlowArgs {
  std::string shadow, rtls, out, format = "csv", columns, transform, fit_points, distance = "stations", model = "constant";
  bool lenient = false, fit_scale = false;
  double margin = 0.3, min_dwell = 10.0;
  // simulate
  std::string scenario, plant, trace_out, truth_out, shadow_out, sim_format = "csv", sim_path = "stations";
  std::string motion = "ideal";
  double jitter = 0.0, dropouts = 1.0, multipath = 0.0;
  bool truncate = false;
  int products = 8, steps = 5;
  unsigned seed = 1;
  double noise = 0.07, rate = 2.0, dwell_min = 30.0, dwell_max = 180.0, stagger = 60.0;
  double start = 1765540800.0;  // 2025-12-12T12:00:00Z
};

int RunSimulate(const FlowArgs& a) {
  if (a.scenario.empty() == a.plant.empty()) return Fail("flow simulate: give exactly one of --scenario or --plant");
  Result<Plant> plant = a.scenario.empty() ? LoadPlantFile(a.plant) : LoadScenario(a.scenario);
  if (!plant.ok()) return Fail(plant.error().ToString());
  std::map<std::string, PlanarPose> poses;
  for (const Facility& f : plant->facilities) {
    if (plant->simulation && plant->simulation->plant_from_facility.count(f.id)) {
      poses[f.id] = plant->simulation->plant_from_facility.at(f.id);
    } else if (f.expected_plant_from_facility) {
      poses[f.id] = *f.expected_plant_from_facility;
    }
  }
  Result<FlowLayout> layout = BuildFlowLayoutFromPoses(*plant, poses, a.margin);
  if (!layout.ok()) return Fail(layout.error().ToString());
  TraceSimOptions o;
  o.seed = a.seed;
  o.noise_sigma = a.noise;
  o.sample_rate_hz = a.rate;
  o.jitter_fraction = a.jitter;
  o.dropouts_per_minute = a.dropouts;
  if (a.motion == "real") {
    o.dropout_min_s = 2.0;
    o.dropout_max_s = 10.0;
  }
  o.multipath_per_minute = a.multipath;
  o.truncate_ends = a.truncate;
  std::vector<ProductRoute> routes;
  if (a.motion == "real") {
    RealisticRouteOptions r;
    r.products = a.products;
    r.steps = a.steps;
    r.start_time = a.start;
    r.stagger_s = a.stagger;
    r.min_dwell_s = a.dwell_min;
    r.max_dwell_s = a.dwell_max;
    r.seed = a.seed;
    routes = MakeRealisticRoutes(*layout, r);
  } else {
    routes = MakeRandomRoutes(*layout, a.products, a.steps, a.start, a.stagger, a.dwell_min, a.dwell_max, a.seed,
                              a.sim_path == "straight" ? DistanceModel::kStraight : DistanceModel::kStationRoute);
  }
  Result<SimulatedTrace> sim = SimulateTrace(*layout, routes, o);
  if (!sim.ok()) return Fail(sim.error().ToString());
  const std::string trace = a.sim_format == "quuppa" ? SimulatedTraceToQuuppaJson(*sim) : SimulatedTraceToCsv(*sim, true);
  if (Status st = WriteFileAtomically(a.trace_out, trace); !st.ok()) return Fail(st.error().ToString());
  if (!a.truth_out.empty()) {
    if (Status st = WriteFileAtomically(a.truth_out, SimulationTruthToCsv(*sim)); !st.ok()) return Fail(st.error().ToString());
  }
  if (!a.shadow_out.empty()) {
    // A perfect capture: every facility at its true pose.
    Shadow shadow;
    shadow.plant_name = plant->name;
    shadow.hall_name = plant->hall_name;
    shadow.captured_at = "2025-12-12T12:00:00Z";
    shadow.camera = "simulated truth (flow simulate)";
    shadow.method = "adjusted";
    shadow.strategy = "fast";
    for (const Facility& f : plant->facilities) {
      FacilityResult r;
      r.id = f.id;
      r.name = f.name;
      r.kind = f.kind;
      r.tag_id = f.tag_id;
      r.found = poses.count(f.id) > 0;
      if (r.found) r.plant_from_facility = poses.at(f.id);
      shadow.facilities.push_back(r);
    }
    const std::filesystem::path dir = a.shadow_out;
    if (Status st = WriteFileAtomically(dir / "layout.json", ShadowToJson(shadow)); !st.ok()) return Fail(st.error().ToString());
    if (Status st = SavePlantFile(dir / "plant.yaml", *plant); !st.ok()) return Fail(st.error().ToString());
  }
  std::cout << "flow simulate: " << routes.size() << " products, " << sim->visits.size() << " visits, "
            << sim->rows.size() << " rows (" << sim->duplicates << " duplicates, " << sim->out_of_order
            << " out of order) -> " << a.trace_out << "\n";
  return 0;
}

int RunAnalysis(const FlowArgs& a) {
  if (a.shadow.empty() || a.rtls.empty() || a.out.empty()) return Fail("flow: --shadow, --rtls and --out are required");
  FlowRunOptions o;
  o.shadow_dir = a.shadow;
  o.trace_path = a.rtls;
  o.out_dir = a.out;
  o.import.lenient = a.lenient;
  o.import.format = a.format == "quuppa" ? RtlsFormat::kQuuppaJson : RtlsFormat::kCsv;
  if (!a.columns.empty()) {
    Result<CsvColumns> c = ParseColumnSpec(a.columns);
    if (!c.ok()) return Fail(c.error().ToString());
    o.import.columns = *c;
  }
  if (!a.transform.empty()) {
    Result<Similarity2d> t = ParseTransformSpec(a.transform);
    if (!t.ok()) return Fail(t.error().ToString());
    o.plant_from_rtls = *t;
  }
  o.fit_points_path = a.fit_points;
  o.fit_scale = a.fit_scale;
  o.flow.margin = a.margin;
  o.flow.min_dwell_s = a.min_dwell;
  o.flow.motion = a.model == "real" ? MotionModel::kReal : MotionModel::kConstantSpeed;
  o.flow.speed_distance = a.distance == "straight"   ? DistanceModel::kStraight
                          : a.distance == "stations" ? DistanceModel::kStationRoute
                                                     : DistanceModel::kPath;
  // A progress line (one per line, so a log keeps it readable) every >= 2 s on a long trace.
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  o.import.progress = [last](int64_t done, int64_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (now - *last < std::chrono::seconds(2) || done >= total) return;
    *last = now;
    std::cerr << "flow: read " << done / (1 << 20) << " of " << total / (1 << 20) << " MiB of the trace\n";
  };
  Result<FlowRun> run = RunFlow(o);
  if (!run.ok()) return Fail(run.error().ToString());
  std::cout << run->summary << "wrote " << a.out << "/{visits.csv,transports.csv,facilities_flow.csv,heatmap.png,spaghetti.svg}\n";
  return 0;
}

RunFn SetupFlow(CLI::App& sub) {
  auto a = std::make_shared<FlowArgs>();
  sub.add_option("--shadow", a->shadow, "Shadow folder: layout.json and plant.yaml");
  sub.add_option("--rtls", a->rtls, "RTLS trace (CSV or Quuppa JSON)");
  sub.add_option("--out", a->out, "Output folder");
  sub.add_flag("--lenient", a->lenient, "Skip malformed rows (counted) instead of stopping");
  sub.add_option("--format", a->format, "Trace format")->check(CLI::IsMember({"csv", "quuppa"}))->capture_default_str();
  sub.add_option("--columns", a->columns, "CSV column names: tag=..,time=..,x=..,y=.. (default tag_id,timestamp,x,y)");
  auto* transform = sub.add_option("--transform", a->transform, "plant_from_rtls as x,y,yaw_deg[,scale] (default identity)");
  auto* fit = sub.add_option("--fit-points", a->fit_points, "CSV name,rtls_x,rtls_y,plant_x,plant_y to fit plant_from_rtls");
  transform->excludes(fit);
  sub.add_flag("--fit-scale", a->fit_scale, "Fit a scale too (similarity instead of rigid)");
  sub.add_option("--margin", a->margin, "Zone margin around each footprint, metres")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub.add_option("--min-dwell", a->min_dwell, "Shortest visit (a shorter stand-still is a pause), seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub.add_option("--model", a->model,
                 "Motion model: constant (issue 7: stand at the work point, constant speed) or real (stand-stills "
                 "anywhere, ramps, UWB noise, multipath; docs/flow.md)")
      ->check(CLI::IsMember({"constant", "real"}))
      ->capture_default_str();
  sub.add_option("--distance", a->distance,
                 "Distance for speeds: the carrier's path as the RTLS saw it, or the layout's station route or "
                 "straight line (times do not depend on it)")
      ->check(CLI::IsMember({"path", "stations", "straight"}))
      ->capture_default_str();
  CLI::App* sim = sub.add_subcommand("simulate", "Simulate an RTLS trace (and its truth) for a plant");
  sim->add_option("--scenario", a->scenario, "Built-in scenario name");
  sim->add_option("--plant", a->plant, "Plant file");
  sim->add_option("--trace", a->trace_out, "Trace file to write")->required();
  sim->add_option("--truth", a->truth_out, "Truth CSV to write (visits and transports)");
  sim->add_option("--shadow-out", a->shadow_out, "Also write a shadow folder at the true poses");
  sim->add_option("--sim-format", a->sim_format, "Trace format")->check(CLI::IsMember({"csv", "quuppa"}))->capture_default_str();
  sim->add_option("--products", a->products, "Number of products")->check(CLI::Range(1, 100000))->capture_default_str();
  sim->add_option("--steps", a->steps, "Facilities per product route")->check(CLI::Range(1, 1000))->capture_default_str();
  sim->add_option("--seed", a->seed, "Random seed")->capture_default_str();
  sim->add_option("--noise", a->noise, "RTLS noise sigma per axis, metres")->check(CLI::NonNegativeNumber)->capture_default_str();
  sim->add_option("--rate", a->rate, "Samples per second per tag")->check(CLI::PositiveNumber)->capture_default_str();
  sim->add_option("--path", a->sim_path, "Product paths of the ideal motion")
      ->check(CLI::IsMember({"stations", "straight"}))
      ->capture_default_str();
  sim->add_option("--motion", a->motion,
                  "ideal: stand at the work point, constant speed; real: 0.3-1.0 m/s^2 ramps, stands anywhere on the "
                  "footprint or at a station, pass-along traffic, 2-10 s drop-outs")
      ->check(CLI::IsMember({"ideal", "real"}))
      ->capture_default_str();
  sim->add_option("--jitter", a->jitter, "Sample interval jitter, fraction")->check(CLI::Range(0.0, 0.49))->capture_default_str();
  sim->add_option("--dropouts", a->dropouts, "Drop-outs per tag and minute")->check(CLI::NonNegativeNumber)->capture_default_str();
  sim->add_option("--multipath", a->multipath, "Multipath bursts (1-3 m) per tag and minute")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sim->add_flag("--truncate", a->truncate, "Tags start reporting inside their first visit and stop inside their last");
  sim->add_option("--margin", a->margin, "Zone margin, metres")->check(CLI::NonNegativeNumber)->capture_default_str();
  return [a, sim] { return sim->parsed() ? RunSimulate(*a) : RunAnalysis(*a); };
}

}  // namespace

PLANTSHADOW_COMMAND(flow, "flow", "Material flow from an RTLS trace on the captured layout", SetupFlow);

}  // namespace plantshadow::cli
