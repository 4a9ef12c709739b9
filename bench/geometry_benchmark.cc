// Timings of the geometry: resection (paper / adjusted / OpenGV) with 5 and 50
// landmarks, and 1000 facility poses with their sigma from a solved camera.
// Every input is checked against the truth before it is timed: noise-free, each
// method must recover the camera to 1e-6; on the noisy inputs that are timed,
// within 50 mm / 0.2 deg. Floors (exit 1 if missed): adjusted resection with 5
// landmarks <= 50 us; 1000 facility poses (+ sigma) <= 5 ms on one core. The
// floors compare CPU time per iteration (single-threaded code), so that other
// processes on a loaded machine do not decide them; wall time is printed too.
// `--json FILE` is passed on as --benchmark_out=FILE --benchmark_out_format=json.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "paper_setup.h"

using namespace plantshadow;         // NOLINT(google-build-using-namespace)
using namespace plantshadow::bench;  // NOLINT(google-build-using-namespace)

namespace {

struct Inputs {
  PaperSetup setup;
  Capture noisy;
  Capture clean;
  std::unique_ptr<CaptureSimulator> sim;
};

const Inputs& GetInputs(int num_landmarks) {
  static std::map<int, Inputs> cache;
  auto it = cache.find(num_landmarks);
  if (it != cache.end()) return it->second;
  Inputs in;
  in.setup = PaperSetup::Make(num_landmarks, 3);
  in.sim = std::make_unique<CaptureSimulator>(in.setup, ErrorModel());
  std::mt19937 rng(11);
  in.noisy = in.sim->Simulate(rng);
  const CaptureSimulator clean_sim(in.setup, ErrorModel::NoiseFree());
  in.clean = clean_sim.Simulate(rng);
  return cache.emplace(num_landmarks, std::move(in)).first->second;
}

bool g_check_failed = false;

Result<Rigid3d> Resect(Method m, const Inputs& in, const Capture& cap, const ErrorModel& model,
                       AdjustedResectionOptions::Solver solver = AdjustedResectionOptions::Solver::kGaussNewtonSchur) {
  if (m == Method::kAdjusted) {
    AdjustedResectionOptions opt;
    opt.solver = solver;
    auto r = SolveAdjustedResection(AdjustedInputs(in.setup, cap, model, *in.sim), opt);
    if (!r.ok()) return r.error();
    return r->plant_from_camera;
  }
  std::vector<Eigen::Vector3d> b, p;
  std::vector<plantshadow::LandmarkBearing> lb;
  for (size_t i = 0; i < cap.landmarks.size(); ++i) {
    b.push_back(cap.landmarks[i].bearing);
    p.push_back(cap.surveyed[i]);
    lb.push_back({in.setup.landmark_ids[i], cap.surveyed[i], cap.landmarks[i].bearing});
  }
  if (m == Method::kOpenGv) return OpenGvResection(b, p);
  auto r = SolveDonnerResection(lb);
  if (!r.ok()) return r.error();
  return r->plant_from_camera;
}

bool CheckPose(const char* what, const Result<Rigid3d>& r, const Rigid3d& truth, double tol_m, double tol_rad) {
  if (!r.ok()) {
    std::fprintf(stderr, "check %s: %s\n", what, r.error().ToString().c_str());
    return false;
  }
  const double et = (r->translation - truth.translation).norm();
  const double er = r->rotation.angularDistance(truth.rotation);
  if (!(et <= tol_m && er <= tol_rad)) {
    std::fprintf(stderr, "check %s: camera off by %.3g m, %.3g rad\n", what, et, er);
    return false;
  }
  return true;
}

void BM_Resection(benchmark::State& state, Method m, AdjustedResectionOptions::Solver solver) {
  const int n = static_cast<int>(state.range(0));
  const Inputs& in = GetInputs(n);
  const std::string what = std::string(MethodName(m)) + "/" + std::to_string(n);
  if (!CheckPose((what + " noise-free").c_str(), Resect(m, in, in.clean, ErrorModel::NoiseFree(), solver),
                 in.setup.plant_from_camera, 1e-6, 1e-6) ||
      !CheckPose((what + " noisy").c_str(), Resect(m, in, in.noisy, in.sim->model(), solver), in.setup.plant_from_camera,
                 0.05, DegToRad(0.2))) {
    g_check_failed = true;
    state.SkipWithError("result does not match the truth");
    return;
  }
  for (auto _ : state) {
    auto r = Resect(m, in, in.noisy, in.sim->model(), solver);
    benchmark::DoNotOptimize(r);
  }
}

// 1000 facility poses with their (x, y, yaw) covariance from one solved camera:
// the direct ray-plane intersection, the pose algebra and the first-order
// propagation (facility_uncertainty.h); the marker yaw is given.
void BM_FacilityPoses1000(benchmark::State& state) {
  const Inputs& in = GetInputs(5);
  const auto res = SolveAdjustedResection(AdjustedInputs(in.setup, in.noisy, in.sim->model(), *in.sim));
  if (!res.ok()) {
    g_check_failed = true;
    state.SkipWithError("resection failed");
    return;
  }
  const CameraPoseWithCovariance cam{res->plant_from_camera, res->covariance};
  // 1000 marks on a grid over the hall, seen from the true camera, noise-free bearings.
  std::vector<MarkerSighting> sightings;
  std::vector<MarkerMounting> mounts;
  std::vector<PlanarPose> truth;
  const Rigid3d camera_from_plant = Inverse(in.setup.plant_from_camera);
  for (int i = 0; i < 1000; ++i) {
    const PlanarPose facility{Eigen::Vector3d(2.0 + 0.5 * (i % 40), 2.0 + 0.6 * (i / 40), 0.0), 0.01 * i};
    MarkerMounting mount;
    mount.facility_from_marker = PlanarPose{Eigen::Vector3d(0.3, -0.2, 1.0), 0.1};
    const PlanarPose marker = facility * mount.facility_from_marker;
    MarkerSighting s;
    s.bearing_in_camera = (camera_from_plant * marker.position).normalized();
    s.sigma_pan = s.sigma_tilt = DegToRad(0.006);
    s.marker_height = 1.0;
    s.marker_yaw_in_plant = marker.yaw;
    s.sigma_marker_yaw = DegToRad(0.1);
    sightings.push_back(s);
    mounts.push_back(mount);
    truth.push_back(facility);
  }
  // Check against the truth with the true camera: exact.
  const CameraPoseWithCovariance true_cam{in.setup.plant_from_camera, res->covariance};
  for (int i = 0; i < 1000; ++i) {
    const auto est = FacilityPoseWithCovariance(true_cam, sightings[i], mounts[i]);
    if (!est.ok() || (est->facility.position.head<2>() - truth[i].position.head<2>()).norm() > 1e-6 ||
        std::abs(WrapAngle(est->facility.yaw - truth[i].yaw)) > 1e-9 || !(est->facility.SigmaRadial() > 0.0)) {
      g_check_failed = true;
      state.SkipWithError("facility pose does not match the truth");
      return;
    }
  }
  for (auto _ : state) {
    double sum = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const auto est = FacilityPoseWithCovariance(cam, sightings[i], mounts[i]);
      sum += est->facility.covariance(0, 0);
    }
    benchmark::DoNotOptimize(sum);
  }
}

// The same with the marker yaw from the 4 tag corners (DLT, decomposition, general yaw) each time.
void BM_FacilityPoses1000WithTagYaw(benchmark::State& state) {
  const Inputs& in = GetInputs(5);
  const ErrorModel& model = in.sim->model();
  const auto res = SolveAdjustedResection(AdjustedInputs(in.setup, in.noisy, model, *in.sim));
  if (!res.ok()) {
    g_check_failed = true;
    state.SkipWithError("resection failed");
    return;
  }
  const CameraPoseWithCovariance cam{res->plant_from_camera, res->covariance};
  const std::vector<double> yaw_sigmas(in.noisy.markers.size(), DegToRad(0.1));
  for (auto _ : state) {
    for (int rep = 0; rep < 125; ++rep) {  // 125 x 8 markers = 1000
      auto r = FacilitiesFromCamera(in.setup, in.noisy, model, *in.sim, cam, yaw_sigmas);
      benchmark::DoNotOptimize(r);
    }
  }
}

class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (!r.error_occurred) times_us[r.benchmark_name()] = r.GetAdjustedCPUTime() * Scale(r.time_unit);
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> times_us;

 private:
  static double Scale(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1e-3;
      case benchmark::kMicrosecond: return 1.0;
      case benchmark::kMillisecond: return 1e3;
      default: return 1e6;
    }
  }
};

}  // namespace

BENCHMARK_CAPTURE(BM_Resection, paper, Method::kPaper, AdjustedResectionOptions::Solver::kGaussNewtonSchur)
    ->Arg(5)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Resection, adjusted, Method::kAdjusted, AdjustedResectionOptions::Solver::kGaussNewtonSchur)
    ->Arg(5)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Resection, adjusted_ceres, Method::kAdjusted, AdjustedResectionOptions::Solver::kCeres)
    ->Arg(5)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Resection, opengv, Method::kOpenGv, AdjustedResectionOptions::Solver::kGaussNewtonSchur)
    ->Arg(5)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FacilityPoses1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FacilityPoses1000WithTagYaw)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  std::vector<std::string> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0 && i + 1 < argc) {
      args.push_back(std::string("--benchmark_out=") + argv[++i]);
      args.emplace_back("--benchmark_out_format=json");
    } else {
      args.emplace_back(argv[i]);
    }
  }
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  int cargc = static_cast<int>(cargs.size());
  benchmark::Initialize(&cargc, cargs.data());
  if (benchmark::ReportUnrecognizedArguments(cargc, cargs.data())) return 1;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  bool ok = !g_check_failed;
  auto floor = [&](const std::string& name, double limit_us) {
    auto it = reporter.times_us.find(name);
    if (it == reporter.times_us.end()) return;  // filtered out
    const bool pass = it->second <= limit_us;
    std::printf("floor %-40s %10.2f us CPU <= %.0f us: %s\n", name.c_str(), it->second, limit_us, pass ? "ok" : "MISSED");
    ok = ok && pass;
  };
  floor("BM_Resection/adjusted/5", 50.0);
  floor("BM_FacilityPoses1000", 5000.0);
  if (g_check_failed) std::fprintf(stderr, "geometry_benchmark: a result did not match the truth\n");
  return ok ? 0 : 1;
}
