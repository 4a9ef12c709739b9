// Scan benchmark: whole captures on the virtual camera, checked against the
// truth, for issue 4's floors.
//
//   paper-line, `--seeds` seeds (default 20): strategy fast + method adjusted,
//     and (`--paper-seeds`, default 5) strategy paper + method paper, each seed
//     drawing a new truth: landmark survey error σ = 5 mm per axis and marker
//     mounting error σ = 2 mm / 0.2° (the geometry accuracy benchmark's model),
//     besides the camera's own seeded mechanics and image noise. Reported: the
//     median over seeds of the per-capture max XY and max |yaw| errors, timing.
//   large-hall, one seed: fast and paper, camera time (`--no-large-paper` skips
//     the paper run, which renders thousands of frames).
// Floors checked (exit 1 when missed): fast+adjusted median max XY <= 15 mm and
// max |yaw| <= 0.5 deg; paper timing within ±25 % of the paper's (rough 180 s,
// fine 8.14 s per marker); large-hall fast total <= 180 s and paper >= 1800 s.
// Every capture must find every tag the camera can see at the true layout (a
// column or another facility between the true camera and a tag hides it from
// any method), else the run fails.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/capture/capture.h"
#include "plantshadow/core/log.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/line_of_sight.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/survey/report.h"

namespace plantshadow {
namespace {

struct Run {
  double max_xy_mm = 0;
  double max_yaw_deg = 0;
  double rms_xy_mm = 0;
  double z_xy2 = 0;  // mean (xy error / reported σ_xy)²: 1 when σ is honest
  double rough_s = 0;
  double fine_s = 0;
  double total_s = 0;
  double per_marker_s = 0;
  double wall_s = 0;
  int missing = 0;  // not found, though in sight at the true layout
  std::string missing_ids;
  int hidden = 0;  // not found and hidden at the true layout
};

// The tags that something stands in front of, seen from the true camera at the
// true layout (the simulation's poses, landmarks where they really are): the
// planned-layout check of plant/line_of_sight.h on a plant whose plan is the truth.
std::set<int> HiddenAtTruth(const Plant& truth) {
  Plant at_truth = truth;
  const SimulationSpec& sim = *truth.simulation;
  at_truth.camera.approximate_position = sim.plant_from_camera.translation;
  for (Facility& f : at_truth.facilities) {
    auto pose = sim.plant_from_facility.find(f.id);
    if (pose != sim.plant_from_facility.end()) f.expected_plant_from_facility = pose->second;
  }
  for (Landmark& l : at_truth.landmarks) {
    auto moved = sim.landmark_true_position.find(l.id);
    if (moved != sim.landmark_true_position.end()) l.position = moved->second;
  }
  std::set<int> hidden;
  for (const HiddenTag& h : HiddenTags(at_truth)) hidden.insert(h.tag_id);
  return hidden;
}

// The truth the virtual camera renders: survey and mounting errors drawn per seed.
Plant PerturbedTruth(const Plant& nominal, unsigned seed) {
  Plant truth = nominal;
  std::mt19937 rng(seed * 7919u + 17u);
  std::normal_distribution<double> survey(0.0, 0.005), mount(0.0, 0.002), mount_yaw(0.0, DegToRad(0.2));
  for (const Landmark& l : truth.landmarks)
    truth.simulation->landmark_true_position[l.id] =
        l.position + Eigen::Vector3d(survey(rng), survey(rng), survey(rng));
  for (Facility& f : truth.facilities) {
    f.facility_from_marker.position += Eigen::Vector3d(mount(rng), mount(rng), 0.0);
    f.facility_from_marker.yaw += mount_yaw(rng);
  }
  truth.simulation->seed = seed;
  return truth;
}

// Overrides of the paper strategy's assumptions (docs/scan.md), to show how its
// timing depends on them; the scan is then run as RunCapture runs it, with only
// these options changed.
struct PaperOverrides {
  double fine_analysis_s = -1.0;   // >= 0: the fine scan's per-frame analysis time
  double rough_analysis_s = -1.0;  // >= 0: the rough scan's
  bool pan_then_tilt = false;      // PaperFineScanOptions::step_axes_together = false
  double fine_slew_speed = -1.0;   // > 0: the fine scan's moves to each tag's approach point
  bool Any() const {
    return fine_analysis_s >= 0.0 || rough_analysis_s >= 0.0 || pan_then_tilt || fine_slew_speed > 0.0;
  }
};

Result<Run> Capture(const Plant& nominal, const Plant& truth, AprilTagDetector& detector,
                    ScanStrategy strategy, SolveMethod method, const PaperOverrides& paper) {
  const auto wall = std::chrono::steady_clock::now();
  auto camera = OpenCamera(truth, "", truth.simulation->seed);
  if (!camera.ok()) return camera.error();
  CaptureOptions options;
  options.strategy = strategy;
  options.method = method;
  Result<CaptureResult> capture = MakeError(ErrorCode::kInternal, "no capture");
  if (strategy == ScanStrategy::kPaper && paper.Any()) {
    const CameraProfile profile = DefaultCameraProfile();
    ScanContext ctx{**camera, detector, profile.zoom, profile.ApproachCorrection(), nominal, {}};
    ScanOptions scan = DefaultScanOptions(strategy);
    scan.angular_sigma = profile.ReadingSigma();
    scan.seed = truth.simulation->seed;
    if (paper.fine_analysis_s >= 0.0) scan.paper.analysis_time_s = paper.fine_analysis_s;
    if (paper.rough_analysis_s >= 0.0) scan.rough.analysis_time_s = paper.rough_analysis_s;
    if (paper.pan_then_tilt) scan.paper.step_axes_together = false;
    if (paper.fine_slew_speed > 0.0) scan.paper.slew_speed = paper.fine_slew_speed;
    auto observations = RunScan(ctx, scan);
    if (!observations.ok()) return observations.error();
    capture = SolveRecorded(nominal, *observations, method);
  } else {
    capture = RunCapture(nominal, **camera, detector, options);
  }
  if (!capture.ok()) return capture.error();
  auto acc = CompareWithTruth(capture->solution.shadow, truth.simulation);
  if (!acc) return MakeError(ErrorCode::kInternal, "no facility to compare");
  Run r;
  r.max_xy_mm = acc->max_xy_error * 1e3;
  r.max_yaw_deg = RadToDeg(acc->max_abs_yaw_error);
  r.rms_xy_mm = acc->rms_xy_error * 1e3;
  r.z_xy2 = acc->mean_normalised_xy_error2;
  const Observations& o = capture->observations;
  r.rough_s = o.rough_scan_seconds;
  r.fine_s = o.fine_scan_seconds;
  r.total_s = o.TotalSeconds();
  r.per_marker_s = o.FineSecondsPerMarker();
  const std::set<int> hidden = HiddenAtTruth(truth);
  for (int id : o.missing_tags) {
    if (hidden.count(id)) {
      ++r.hidden;
      continue;
    }
    ++r.missing;
    r.missing_ids += (r.missing_ids.empty() ? "" : " ") + std::to_string(id);
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  return r;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json Summarise(const std::string& name, const std::vector<Run>& runs) {
  if (runs.empty()) return {{"case", name}, {"seeds", 0}};
  std::vector<double> xy, yaw, rms, z_xy2, rough, per, total, wall;
  for (const Run& r : runs) {
    xy.push_back(r.max_xy_mm);
    yaw.push_back(r.max_yaw_deg);
    rms.push_back(r.rms_xy_mm);
    z_xy2.push_back(r.z_xy2);
    rough.push_back(r.rough_s);
    per.push_back(r.per_marker_s);
    total.push_back(r.total_s);
    wall.push_back(r.wall_s);
  }
  std::printf(
      "%-28s seeds %2zu  max XY %6.1f mm  max |yaw| %5.2f deg  RMS XY %5.1f mm  (err/sigma)^2 %5.2f  rough %6.1f "
      "s  fine %5.2f s/marker  total %7.1f s  (wall %5.1f s)\n",
      name.c_str(), runs.size(), Median(xy), Median(yaw), Median(rms), Median(z_xy2), Median(rough), Median(per),
      Median(total), Median(wall));
  return {{"case", name},
          {"seeds", runs.size()},
          {"max_xy_error_mm_median", Median(xy)},
          {"max_abs_yaw_error_deg_median", Median(yaw)},
          {"rms_xy_error_mm_median", Median(rms)},
          {"mean_normalised_xy_error_squared_median", Median(z_xy2)},
          {"rough_scan_s_median", Median(rough)},
          {"fine_scan_per_marker_s_median", Median(per)},
          {"total_s_median", Median(total)},
          {"wall_s_median", Median(wall)}};
}

int Main(int argc, char** argv) {
  CLI::App app{"scan benchmark: whole captures on the virtual camera against the truth"};
  std::string json_path;
  int seeds = 20;
  int paper_seeds = 5;
  bool large_paper = true;
  bool large = true;
  PaperOverrides paper_overrides;
  int first_seed = 1;
  bool verbose = false;
  app.add_option("--json", json_path, "Write the figures as JSON");
  app.add_option("--paper-analysis-s", paper_overrides.fine_analysis_s,
                 "Per-frame image analysis time of the paper strategy's fine scan, s (default: its stated "
                 "assumption, docs/scan.md); to see how the paper timing depends on it");
  app.add_option("--paper-rough-analysis-s", paper_overrides.rough_analysis_s,
                 "The same for the paper strategy's rough scan");
  app.add_flag("--paper-pan-then-tilt", paper_overrides.pan_then_tilt,
               "Paper fine scan: step pan until centred, then tilt (default: both axes in each step)");
  app.add_option("--paper-fine-slew-speed", paper_overrides.fine_slew_speed,
                 "Paper fine scan: speed fraction of the move to each tag's approach point (default 1; 0.01 "
                 "if the 1 % of its steps were set once for the whole fine scan)")
      ->check(CLI::Range(0.001, 1.0));
  app.add_option("--seeds", seeds, "paper-line seeds for fast + adjusted");
  app.add_option("--paper-seeds", paper_seeds, "paper-line seeds for paper + paper");
  app.add_flag("!--no-large-paper", large_paper, "Skip the paper strategy on large-hall");
  app.add_flag("!--no-large", large, "Skip large-hall");
  app.add_option("--first-seed", first_seed,
                 "First seed of each case (seeds first_seed, first_seed + 1, ...)");
  app.add_flag("-v,--verbose", verbose, "Log debug messages (the scans' steps)");
  CLI11_PARSE(app, argc, argv);
  if (verbose) SetLogLevel(LogLevel::kDebug);

  auto detector = AprilTagDetector::Create({});
  if (!detector.ok()) return std::cerr << detector.error().ToString() << "\n", 1;
  auto line = LoadScenario("paper-line");
  if (!line.ok()) return std::cerr << line.error().ToString() << "\n", 1;

  nlohmann::json out = nlohmann::json::array();
  bool ok = true;
  auto run_cases = [&](const Plant& nominal, int n, ScanStrategy s, SolveMethod m, const std::string& name,
                       std::vector<Run>* runs) {
    for (int seed = first_seed; seed < first_seed + n; ++seed) {
      auto r = Capture(nominal, PerturbedTruth(nominal, static_cast<unsigned>(seed)), *detector, s, m,
                       paper_overrides);
      if (!r.ok()) {
        std::cerr << name << " seed " << seed << ": " << r.error().ToString() << "\n";
        ok = false;
        return;
      }
      if (r->missing > 0) {
        std::cerr << name << " seed " << seed << ": " << r->missing << " tags in sight not found ("
                  << r->missing_ids << ")\n";
        ok = false;
      }
      if (r->hidden > 0)
        std::printf("  %s seed %d: %d tags hidden at the true layout, not found (as they cannot be)\n",
                    name.c_str(), seed, r->hidden);
      if (s == ScanStrategy::kPaper)
        std::printf(
            "  %s seed %d: rough %.1f s, fine %.2f s/marker, total %.1f s, max XY %.1f mm, max |yaw| %.2f "
            "deg "
            "(wall %.1f s)\n",
            name.c_str(), seed, r->rough_s, r->per_marker_s, r->total_s, r->max_xy_mm, r->max_yaw_deg,
            r->wall_s);
      runs->push_back(*r);
    }
  };
  std::vector<Run> fast, paper;
  run_cases(*line, seeds, ScanStrategy::kFast, SolveMethod::kAdjusted, "paper-line fast+adjusted", &fast);
  run_cases(*line, paper_seeds, ScanStrategy::kPaper, SolveMethod::kPaper, "paper-line paper+paper", &paper);
  const nlohmann::json jf = Summarise("paper-line fast+adjusted", fast);
  const nlohmann::json jp = Summarise("paper-line paper+paper", paper);
  out.push_back(jf);
  out.push_back(jp);
  auto floor = [&](bool pass, const std::string& what) {
    std::printf("  %s %s\n", pass ? "ok    " : "MISSED", what.c_str());
    ok = ok && pass;
  };
  if (!fast.empty()) {
    floor(jf["max_xy_error_mm_median"].get<double>() <= 15.0, "fast+adjusted median max XY <= 15 mm");
    floor(jf["max_abs_yaw_error_deg_median"].get<double>() <= 0.5,
          "fast+adjusted median max |yaw| <= 0.5 deg");
  }
  if (!paper.empty()) {
    // Timing fidelity: the paper's figures (section 4.4, Figure 15), medians over seeds.
    const double rough = jp["rough_scan_s_median"].get<double>();
    const double per = jp["fine_scan_per_marker_s_median"].get<double>();
    char what[160];
    std::snprintf(what, sizeof what, "paper strategy rough scan %.1f s within 180 s +-25 %% (%+.0f %%)",
                  rough, 100.0 * (rough / 180.0 - 1.0));
    floor(rough >= 0.75 * 180.0 && rough <= 1.25 * 180.0, what);
    std::snprintf(what, sizeof what,
                  "paper strategy fine scan %.2f s/marker within 8.14 s/marker +-25 %% (%+.0f %%)", per,
                  100.0 * (per / 8.14 - 1.0));
    floor(per >= 0.75 * 8.14 && per <= 1.25 * 8.14, what);
  }

  if (large) {
    auto hall = LoadScenario("large-hall");
    if (!hall.ok()) return std::cerr << hall.error().ToString() << "\n", 1;
    std::vector<Run> lf, lp;
    run_cases(*hall, 1, ScanStrategy::kFast, SolveMethod::kAdjusted, "large-hall fast+adjusted", &lf);
    if (!lf.empty()) {
      out.push_back(Summarise("large-hall fast+adjusted", lf));
      floor(lf[0].total_s <= 180.0, "large-hall fast total <= 180 s camera time");
    }
    if (large_paper) {
      run_cases(*hall, 1, ScanStrategy::kPaper, SolveMethod::kPaper, "large-hall paper+paper", &lp);
      if (!lp.empty()) {
        out.push_back(Summarise("large-hall paper+paper", lp));
        floor(lp[0].total_s >= 1800.0, "large-hall paper total >= 1800 s camera time");
      }
    }
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace plantshadow

int main(int argc, char** argv) { return plantshadow::Main(argc, argv); }
