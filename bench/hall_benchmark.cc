// Real-hall benchmark (issue 14): whole captures on the virtual camera of a hall
// whose floor is not flat, with a facility on a plinth, marks not quite level and
// tags not printed to scale; each capture solved four ways from one scan:
//   measured  the adjusted chain, each mark's height measured (the plant file
//             states a DIN 18202 row-3 floor, nothing surveyed)
//   grid      the same with the floor levelled on a 2 m grid, σ 2 mm
//   assumed   the adjusted chain with the planned height (the method before issue 14)
//   paper     the paper's chain (Hermann et al. 2023), planned height
// Truth per seed: the floor (plant/floor.h, seeded, 85 % of its row's limit), the
// landmark survey and the mark mounting errors the plant file states (each
// landmark's survey_sigma, each facility's mounting σ), a 100 mm plinth under PR1
// (learning-factory), marks tilted up to 0.5 deg, a per-tag print σ of 0.05 % (and
// a batch error in one case), the camera's seeded mechanics and image noise.
// Reported per case and solve: medians over seeds of the max and RMS XY error,
// the max XY the reported σ themselves allow (draws from each facility's
// covariance: the error model's limit), mean (error / σ_xy)², the share beyond
// 2 σ_xy, plinth flagged / its XY error, false flags. Floors (issue 14) printed.
#include <CLI/CLI.hpp>
#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/hall_truth.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/scan/scan.h"
#include "plantshadow/survey/mark_height.h"
#include "plantshadow/survey/report.h"
#include "plantshadow/survey/solve.h"
#include "plantshadow/vision/apriltag_detector.h"

namespace plantshadow {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The survey and mounting errors the plant file states, drawn per seed.
Plant PerturbedTruth(const Plant& nominal, unsigned seed) {
  Plant truth = nominal;
  std::mt19937 rng(seed * 7919u + 17u);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (const Landmark& l : truth.landmarks)
    truth.simulation->landmark_true_position[l.id] =
        l.position + l.survey_sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
  for (Facility& f : truth.facilities) {
    f.facility_from_marker.position += f.mounting_sigma_position * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    f.facility_from_marker.yaw += f.mounting_sigma_yaw * n01(rng);
  }
  truth.simulation->seed = seed;
  return truth;
}

// One fast scan of the truth, aimed with the nominal plant (as a capture does).
Result<Observations> Scan(const Plant& nominal, const Plant& truth, AprilTagDetector& detector) {
  auto camera = SimPtzCamera::Create(truth);
  if (!camera.ok()) return camera.error();
  const CameraProfile profile = DefaultCameraProfile();
  ScanContext ctx{**camera, detector, profile.zoom, profile.ApproachCorrection(), nominal, {}};
  ScanOptions scan = DefaultScanOptions(ScanStrategy::kFast);
  scan.angular_sigma = profile.ReadingSigma();
  scan.seed = truth.simulation->seed;
  return RunScan(ctx, scan);
}

// ---------------------------------------------------------------------------
// The real hall (issue 14): one capture per seed and truth, solved four ways.

struct HallTruthCase {
  std::string name;
  std::string scenario;
  FloorTolerance floor = FloorTolerance::kFlat;
  double batch = 0.0;             // print scale of the batch
  double per_tag_sigma = 0.0;     // and of each tag
  bool tilt = false;              // marks tilted up to 0.5 deg
  std::string plinth;             // a facility on a 100 mm plinth the plan does not know of
};

struct HallSolve {
  double max_xy_mm = 0, rms_xy_mm = 0, z_xy2 = 0, max_yaw_deg = 0;
  double limit_max_xy_mm = 0;   // the max XY the reported σ allow (median of max |N(0, Σ_i)| over draws)
  double beyond_2sigma = 0;     // fraction of facilities
  int flagged_plinth = 0;       // the plinth facility flagged (0/1)
  double plinth_xy_mm = 0;
  int false_flags = 0;          // other facilities flagged
  int facilities = 0;
};

// The true floor drawn per seed, plinth, tilts, print errors on top of PerturbedTruth.
Plant RealHallTruth(const Plant& nominal, const HallTruthCase& c, unsigned seed) {
  Plant truth = PerturbedTruth(nominal, seed);
  SimulationSpec& sim = *truth.simulation;
  sim.floor = {c.floor, seed, 0.85};
  sim.print_scale = {c.batch, c.per_tag_sigma};
  std::mt19937 rng(seed * 31u + 7u);
  std::uniform_real_distribution<double> tilt(-DegToRad(0.5), DegToRad(0.5));
  if (c.tilt)
    for (const Facility& f : truth.facilities) sim.marker_tilt[f.id] = Eigen::Vector2d(tilt(rng), tilt(rng));
  if (!c.plinth.empty()) sim.plant_from_facility.at(c.plinth).position.z() += 0.1;
  return truth;
}

// The plant as a user who levelled the floor on a 2 m grid (σ 2 mm) would write it.
Plant WithSurveyedGrid(const Plant& nominal, const Plant& truth, unsigned seed) {
  Plant p = nominal;
  const HallTruth hall(truth);
  std::mt19937 rng(seed * 131u + 3u);
  std::normal_distribution<double> noise(0.0, 0.002);
  FloorGrid g;
  g.spacing = 2.0;
  g.nx = static_cast<int>(std::floor(p.hall.length / g.spacing)) + 1;
  g.ny = static_cast<int>(std::floor(p.hall.width / g.spacing)) + 1;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.heights.push_back(hall.FloorHeight(i * g.spacing, j * g.spacing) + noise(rng));
  p.floor.survey_grid = g;
  p.floor.survey_sigma = 0.002;
  return p;
}

HallSolve Score(const Plant& truth, const Solution& solution, const std::string& plinth) {
  HallSolve h;
  auto acc = CompareWithTruth(solution.shadow, truth.simulation);
  if (!acc) return h;
  h.max_xy_mm = acc->max_xy_error * 1e3;
  h.rms_xy_mm = acc->rms_xy_error * 1e3;
  h.z_xy2 = acc->mean_normalised_xy_error2;
  h.max_yaw_deg = RadToDeg(acc->max_abs_yaw_error);
  h.facilities = static_cast<int>(acc->facilities.size());
  h.beyond_2sigma = h.facilities ? static_cast<double>(acc->beyond_2_sigma_xy) / h.facilities : 0.0;
  // The error model's own limit: draw every facility's XY error from its reported
  // covariance, take the max over facilities, the median over 201 draws.
  std::mt19937 rng(17u);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> maxima;
  for (int d = 0; d < 201; ++d) {
    double worst = 0.0;
    for (const FacilityResult& f : solution.shadow.facilities) {
      if (!f.found) continue;
      const Eigen::LLT<Eigen::Matrix2d> llt(f.covariance.topLeftCorner<2, 2>());
      if (llt.info() != Eigen::Success) continue;
      worst = std::max(worst, (llt.matrixL() * Eigen::Vector2d(n01(rng), n01(rng))).norm());
    }
    maxima.push_back(worst);
  }
  h.limit_max_xy_mm = 1e3 * Median(maxima);
  for (const FacilityResult& f : solution.shadow.facilities) {
    const bool flagged = f.height && f.height->off_plan;
    if (f.id == plinth) {
      h.flagged_plinth = flagged ? 1 : 0;
      for (const FacilityError& e : acc->facilities)
        if (e.id == f.id) h.plinth_xy_mm = e.xy_error * 1e3;
    } else if (flagged) {
      ++h.false_flags;
    }
  }
  return h;
}

nlohmann::json SummariseHall(const std::string& name, const std::vector<HallSolve>& runs) {
  std::vector<double> xy, rms, z2, yaw, beyond, plinth_xy, limit;
  int flagged = 0, false_flags = 0, facilities = 0;
  for (const HallSolve& r : runs) {
    xy.push_back(r.max_xy_mm);
    rms.push_back(r.rms_xy_mm);
    z2.push_back(r.z_xy2);
    yaw.push_back(r.max_yaw_deg);
    beyond.push_back(100.0 * r.beyond_2sigma);
    plinth_xy.push_back(r.plinth_xy_mm);
    limit.push_back(r.limit_max_xy_mm);
    flagged += r.flagged_plinth;
    false_flags += r.false_flags;
    facilities += r.facilities;
  }
  if (runs.empty()) return {{"case", name}, {"seeds", 0}};
  std::printf("%-58s seeds %2zu  max XY %6.1f mm (sigma model %5.1f)  RMS %5.1f mm  (err/s)^2 %5.2f  >2s %4.1f %%  "
              "max|yaw| %4.2f deg  plinth flagged %d/%zu (XY %5.1f mm)  false flags %d/%d\n",
              name.c_str(), runs.size(), Median(xy), Median(limit), Median(rms), Median(z2), Median(beyond),
              Median(yaw), flagged, runs.size(), Median(plinth_xy), false_flags, facilities);
  return {{"case", name},
          {"seeds", runs.size()},
          {"max_xy_error_mm_median", Median(xy)},
          {"sigma_model_max_xy_mm_median", Median(limit)},
          {"rms_xy_error_mm_median", Median(rms)},
          {"mean_normalised_xy_error_squared_median", Median(z2)},
          {"beyond_2_sigma_percent_median", Median(beyond)},
          {"max_abs_yaw_error_deg_median", Median(yaw)},
          {"plinth_flagged", flagged},
          {"plinth_xy_error_mm_median", Median(plinth_xy)},
          {"false_flags", false_flags},
          {"facilities", facilities}};
}

// Every case's captures, solved measured (row-3 prior), measured with a surveyed
// grid, assumed (the method before issue 14) and by the paper method.
bool RunRealHall(AprilTagDetector& detector, int seeds, int first_seed, nlohmann::json* out) {
  const HallTruthCase cases[] = {
      {"learning-factory DIN row 3 + PR1 plinth", "learning-factory", FloorTolerance::kDin18202Row3, 0.0, 0.0005,
       true, "PR1"},
      {"learning-factory DIN row 3 + PR1 plinth + batch 0.5 %", "learning-factory", FloorTolerance::kDin18202Row3,
       0.005, 0.0005, true, "PR1"},
      {"learning-factory flat", "learning-factory", FloorTolerance::kFlat, 0.0, 0.0, false, ""},
      {"paper-line DIN row 3", "paper-line", FloorTolerance::kDin18202Row3, 0.0, 0.0005, true, ""},
      {"paper-line flat", "paper-line", FloorTolerance::kFlat, 0.0, 0.0, false, ""},
  };
  bool ok = true;
  for (const HallTruthCase& c : cases) {
    auto nominal = LoadScenario(c.scenario);
    if (!nominal.ok()) return std::cerr << nominal.error().ToString() << "\n", false;
    std::vector<HallSolve> measured, surveyed, assumed, paper, told_flat;
    for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
      const Plant truth = RealHallTruth(*nominal, c, static_cast<unsigned>(seed));
      auto scanned = Scan(*nominal, truth, detector);
      if (!scanned.ok()) {
        std::cerr << c.name << " seed " << seed << ": " << scanned.error().ToString() << "\n";
        ok = false;
        continue;
      }
      const Observations& o = *scanned;
      const Plant grid = WithSurveyedGrid(*nominal, truth, static_cast<unsigned>(seed));
      SolveOptions assumed_options;
      assumed_options.height = HeightMode::kAssumed;
      SolveOptions paper_options;
      paper_options.method = SolveMethod::kPaper;
      auto solve = [&](const Plant& plant, const SolveOptions& opt, std::vector<HallSolve>* into) {
        auto s = SolveShadow(plant, o, opt);
        if (!s.ok()) {
          std::cerr << c.name << " seed " << seed << ": " << s.error().ToString() << "\n";
          ok = false;
          return;
        }
        into->push_back(Score(truth, *s, c.plinth));
      };
      solve(*nominal, SolveOptions{}, &measured);
      solve(grid, SolveOptions{}, &surveyed);
      solve(*nominal, assumed_options, &assumed);
      solve(*nominal, paper_options, &paper);
      if (c.floor == FloorTolerance::kFlat) {  // the user who knows the floor is flat and says so
        Plant flat = *nominal;
        flat.floor.tolerance = FloorTolerance::kFlat;
        solve(flat, SolveOptions{}, &told_flat);
      }
      if (!measured.empty() && !assumed.empty())
        std::printf("  %s seed %d: max XY measured %.1f mm (sigma model %.1f), grid %.1f, assumed %.1f, paper %.1f; "
                    "(err/s)^2 %.2f / %.2f / %.2f\n",
                    c.name.c_str(), seed, measured.back().max_xy_mm, measured.back().limit_max_xy_mm,
                    surveyed.empty() ? 0.0 : surveyed.back().max_xy_mm, assumed.back().max_xy_mm,
                    paper.empty() ? 0.0 : paper.back().max_xy_mm, measured.back().z_xy2,
                    surveyed.empty() ? 0.0 : surveyed.back().z_xy2, assumed.back().z_xy2);
      std::fflush(stdout);
    }
    out->push_back(SummariseHall(c.name + ", measured", measured));
    out->push_back(SummariseHall(c.name + ", measured, 2 m grid", surveyed));
    out->push_back(SummariseHall(c.name + ", assumed", assumed));
    out->push_back(SummariseHall(c.name + ", paper method", paper));
    if (!told_flat.empty()) out->push_back(SummariseHall(c.name + ", measured, plant file says flat", told_flat));
  }
  return ok;
}

// --diagnose-ranges: every fine sighting of a measure mark in one capture, its
// range from the quad (survey/mark_height.h, at the solved camera, print scale
// not divided out) against the true range, with the quad's size and the view
// angle: where a range error beyond its σ comes from.
bool DiagnoseRanges(AprilTagDetector& detector, const std::string& scenario, FloorTolerance floor, unsigned seed,
                    const std::string& response) {
  auto nominal = LoadScenario(scenario);
  if (!nominal.ok()) return false;
  HallTruthCase c;
  c.floor = floor;
  Plant truth = RealHallTruth(*nominal, c, seed);
  truth.simulation->imaging.response = response;
  auto scanned = Scan(*nominal, truth, detector);
  if (!scanned.ok()) return std::cerr << scanned.error().ToString() << "\n", false;
  auto solved = SolveShadow(*nominal, *scanned, SolveOptions{});
  if (!solved.ok()) return std::cerr << solved.error().ToString() << "\n", false;
  const HallTruth hall(truth);
  const Rigid3d& camera = solved->shadow.plant_from_camera;
  const Eigen::Vector3d true_centre = truth.simulation->plant_from_camera.translation;
  std::printf("%-6s %4s %7s %7s %8s %8s %7s %6s %7s\n", "id", "tag", "edge", "off-nad", "range", "err mm",
              "err/s", "s mm", "cam mm");
  for (const TagObservation& t : scanned->tags) {
    if (t.phase != ScanPhase::kFine) continue;
    const Facility* f = nullptr;
    for (const Facility& fac : nominal->facilities)
      if (fac.tag_id == t.tag_id) f = &fac;
    if (!f) continue;
    auto quad = TagRangeOf(*scanned, t, camera.RotationMatrix(), Eigen::Vector3d::UnitZ(), nominal->markers.QuadEdge(),
                           SolveOptions{}.min_corner_sigma_px);
    if (!quad.ok()) continue;
    const Eigen::Vector3d mark = hall.PlantFromMarker(*f).translation;
    const double true_range = (mark - camera.translation).norm();
    const double err = quad->range.range - true_range;
    const double sigma = quad->range.relative_sigma * true_range;
    const Eigen::Vector3d ray = (mark - camera.translation).normalized();
    std::printf("%-6s %4d %7.1f %7.1f %8.3f %8.1f %7.2f %6.1f %7.1f%s\n", f->id.c_str(), t.tag_id, quad->edge_px,
                RadToDeg(std::acos(std::min(1.0, -ray.z()))), true_range, 1e3 * err, err / sigma, 1e3 * sigma,
                1e3 * (camera.translation - true_centre).norm(), QuadIsSquare(*quad) ? "" : "  not square");
  }
  return true;
}

int Main(int argc, char** argv) {
  CLI::App app{"real-hall benchmark: floors, plinths, print scale; measured vs assumed heights"};
  int seeds = 3;
  int first_seed = 1;
  std::string json_path;
  app.add_option("--seeds", seeds, "seeds per case")->check(CLI::PositiveNumber);
  app.add_option("--first-seed", first_seed, "first seed");
  app.add_option("--json", json_path, "write the figures as JSON");
  std::string diagnose, response = "srgb";
  app.add_option("--response", response, "with --diagnose-ranges: the virtual camera's and the detector's response");
  app.add_option("--diagnose-ranges", diagnose, "only list the quad ranges of one capture of SCENARIO (flat floor, --first-seed)");
  CLI11_PARSE(app, argc, argv);
  AprilTagDetectorOptions detector_options;
  auto parsed_response = ParseCameraResponse(response);
  if (!parsed_response.ok()) return std::cerr << parsed_response.error().ToString() << "\n", 1;
  detector_options.response = *parsed_response;
  auto detector = AprilTagDetector::Create(diagnose.empty() ? AprilTagDetectorOptions{} : detector_options);
  if (!detector.ok()) return std::cerr << detector.error().ToString() << "\n", 1;
  if (!diagnose.empty())
    return DiagnoseRanges(*detector, diagnose, FloorTolerance::kFlat, static_cast<unsigned>(first_seed), response) ? 0
                                                                                                                   : 1;
  nlohmann::json out = nlohmann::json::array();
  const bool ok = RunRealHall(*detector, seeds, first_seed, &out);
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace plantshadow

int main(int argc, char** argv) { return plantshadow::Main(argc, argv); }
