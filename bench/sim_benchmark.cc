// The virtual camera's speed and faithfulness on the paper-line scenario.
//
// Self-check first (exit 1 if it fails): a 1920x1080 frame of paper-line at
// the rough-scan zoom 2222, aimed at facility F4's mark, is rendered through
// SimPtzCamera (all mechanics and imaging errors on) and detected with
// vision/AprilTagDetector; every tag that TruthOf says is fully visible with a
// quad edge >= 14 px must be detected with its id, centre and corners within
// 0.3 px (quad edge >= 50 px) or 1.0 px (smaller), and nothing else detected.
// Then timings, median over --frames frames (different frame indices, so noise
// and JPEG differ): render (scene -> JPEG-decoded image) and detect.
// Wall and process CPU time are both reported (CPU time over all threads: on a
// machine shared with other jobs the wall time says little).
// Floors (exit 1 if missed, unless --no-floors): render <= 50 ms, detect <= 15 ms,
// peak RSS (getrusage ru_maxrss) <= 400 MB.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/vision/apriltag_detector.h"

using namespace plantshadow;  // NOLINT(google-build-using-namespace)

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double NowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sim_benchmark: render and detect speed of the virtual camera on paper-line"};
  std::string json_path;
  int frames = 20;
  double zoom = 800.0;
  bool no_floors = false;
  app.add_option("--json", json_path, "write the figures as JSON to FILE");
  app.add_option("--frames", frames, "frames to time (median)")->check(CLI::Range(1, 10000));
  app.add_option("--zoom", zoom, "zoom step of the timed frame")->check(CLI::Range(1.0, 9999.0));
  app.add_flag("--no-floors", no_floors, "report the floors but do not fail on them");
  CLI11_PARSE(app, argc, argv);

  Result<Plant> plant = LoadScenario("paper-line");
  if (!plant.ok()) {
    std::cerr << "sim_benchmark: " << plant.error().ToString() << "\n";
    return 1;
  }
  Result<std::unique_ptr<SimPtzCamera>> camera = SimPtzCamera::Create(*plant);
  if (!camera.ok()) {
    std::cerr << "sim_benchmark: " << camera.error().ToString() << "\n";
    return 1;
  }
  SimPtzCamera& cam = **camera;
  const double t_detector0 = NowMs();
  Result<AprilTagDetector> detector = AprilTagDetector::Create();
  if (!detector.ok()) {
    std::cerr << "sim_benchmark: " << detector.error().ToString() << "\n";
    return 1;
  }
  const double detector_create_ms = NowMs() - t_detector0;

  // Aim at F4's mark with the ideal (uncorrected) angles: the systematic errors
  // move the view by about a degree, well inside the field of view.
  const Facility* f4 = plant->FindFacility("F4");
  const SimulationSpec& sim = *plant->simulation;
  const Eigen::Vector3d mark = (sim.plant_from_facility.at("F4") * f4->facility_from_marker).position;
  const PanTilt aim = PanTiltFromBearing(sim.plant_from_camera.rotation.inverse() *
                                         (mark - sim.plant_from_camera.translation));
  if (!cam.MoveAbsolute({aim.pan, aim.tilt, zoom}, 1.0).ok() || !cam.WaitUntilIdle(60.0).ok()) {
    std::cerr << "sim_benchmark: the camera refused the aim\n";
    return 1;
  }
  Result<Frame> frame = cam.GrabFrame();
  if (!frame.ok()) {
    std::cerr << "sim_benchmark: " << frame.error().ToString() << "\n";
    return 1;
  }
  const std::vector<TagTruth> truth = *cam.TruthOf(*frame);
  const Result<std::vector<TagDetection>> detections = detector->Detect(frame->image);
  if (!detections.ok()) {
    std::cerr << "sim_benchmark: " << detections.error().ToString() << "\n";
    return 1;
  }
  std::map<int, const TagDetection*> by_id;
  for (const TagDetection& d : *detections) by_id[d.id] = &d;
  int expected = 0;
  int found = 0;
  double max_corner_err = 0.0;
  double max_corner_err_large = 0.0;
  std::vector<std::string> failures;
  for (const TagTruth& t : truth) {
    if (!t.fully_visible || t.min_edge_px < 14.0) continue;
    ++expected;
    auto it = by_id.find(t.tag_id);
    if (it == by_id.end()) {
      failures.push_back("tag " + std::to_string(t.tag_id) + " (" + t.owner + ", quad edge " +
                         std::to_string(t.min_edge_px) + " px) not detected");
      continue;
    }
    ++found;
    double err = (it->second->centre - t.centre).norm();
    for (int i = 0; i < 4; ++i) err = std::max(err, (it->second->corners[i] - t.corners[i]).norm());
    max_corner_err = std::max(max_corner_err, err);
    const double tol = t.min_edge_px >= 50.0 ? 0.3 : 1.0;
    if (t.min_edge_px >= 50.0) max_corner_err_large = std::max(max_corner_err_large, err);
    if (err > tol) {
      failures.push_back("tag " + std::to_string(t.tag_id) + ": corner error " + std::to_string(err) + " px > " +
                         std::to_string(tol));
    }
  }
  for (const TagDetection& d : *detections) {
    bool known = false;
    for (const TagTruth& t : truth) known = known || t.tag_id == d.id;
    if (!known) failures.push_back("phantom detection of tag " + std::to_string(d.id));
  }
  if (expected < 3) failures.push_back("fewer than 3 tags expected in the view: the check would be empty");

  std::cout << "self-check: " << found << "/" << expected << " expected tags found, max corner/centre error "
            << max_corner_err << " px";
  if (!failures.empty()) {
    std::cout << "\nsim_benchmark: SELF-CHECK FAILED\n";
    for (const auto& f : failures) std::cout << "  " << f << "\n";
    return 1;
  }
  std::cout << " (ok)\n";

  // Timings.
  std::vector<double> render_ms;
  std::vector<double> detect_ms;
  std::vector<double> render_cpu_ms;
  std::vector<double> detect_cpu_ms;
  for (int i = 0; i < frames; ++i) {
    RenderView view = cam.CurrentView(static_cast<std::uint64_t>(1000 + i));
    const double c0 = CpuMs();
    const double t0 = NowMs();
    const cv::Mat image = cam.renderer().Render(view);
    const double t1 = NowMs();
    const double c1 = CpuMs();
    const Result<std::vector<TagDetection>> d = detector->Detect(image);
    const double t2 = NowMs();
    const double c2 = CpuMs();
    render_cpu_ms.push_back(c1 - c0);
    detect_cpu_ms.push_back(c2 - c1);
    if (!d.ok() || d->size() < static_cast<size_t>(found)) {
      std::cerr << "sim_benchmark: frame " << i << " lost detections\n";
      return 1;
    }
    render_ms.push_back(t1 - t0);
    detect_ms.push_back(t2 - t1);
  }
  const double render_median = Median(render_ms);
  const double detect_median = Median(detect_ms);
  const double rss_mb = PeakRssMb();
  const bool render_ok = render_median <= 50.0;
  const bool detect_ok = detect_median <= 15.0;
  const bool rss_ok = rss_mb <= 400.0;
  std::cout << "render 1920x1080 paper-line (zoom " << zoom << "): median " << render_median << " ms (floor 50) "
            << (render_ok ? "ok" : "MISSED") << "\n"
            << "render CPU time (all threads): median " << Median(render_cpu_ms) << " ms\n"
            << "detect CPU time (all threads): median " << Median(detect_cpu_ms) << " ms\n"
            << "detect: median " << detect_median << " ms (floor 15) " << (detect_ok ? "ok" : "MISSED") << "\n"
            << "detector creation: " << detector_create_ms << " ms\n"
            << "peak RSS: " << rss_mb << " MB (floor 400) " << (rss_ok ? "ok" : "MISSED") << "\n";

  if (!json_path.empty()) {
    nlohmann::json j;
    j["benchmark"] = "sim";
    j["scenario"] = "paper-line";
    j["zoom"] = zoom;
    j["frames"] = frames;
    j["tags_expected"] = expected;
    j["tags_found"] = found;
    j["max_corner_error_px"] = max_corner_err;
    j["max_corner_error_px_large_quads"] = max_corner_err_large;
    j["render_ms_median"] = render_median;
    j["detect_ms_median"] = detect_median;
    j["render_cpu_ms_median"] = Median(render_cpu_ms);
    j["detect_cpu_ms_median"] = Median(detect_cpu_ms);
    j["detector_create_ms"] = detector_create_ms;
    j["peak_rss_mb"] = rss_mb;
    j["floors"] = {{"render_ms", 50.0}, {"detect_ms", 15.0}, {"peak_rss_mb", 400.0}};
    j["floors_met"] = render_ok && detect_ok && rss_ok;
    std::ofstream f(json_path);
    f << j.dump(2) << "\n";
    if (!f) {
      std::cerr << "sim_benchmark: cannot write " << json_path << "\n";
      return 1;
    }
  }
  if (!no_floors && !(render_ok && detect_ok && rss_ok)) return 1;
  return 0;
}
