// AprilTag detection on a 1920x1080 frame with six tagStandard52h13 tags
// (quads 60..200 px, rotated, tilted), anti-aliased (vision/synthetic_tag.h).
// Before timing, every configuration must find all six tags with the right
// ids and corners within 0.3 px of the truth; otherwise the benchmark fails.
// Configurations: decimation, threads, our sub-pixel fit, libapriltag's own
// threshold default (min_white_black_diff 5, against our 20), and regions of
// interest (one 1.6x square around each tag, as a scan that predicts its tags
// would ask). Also reports the detector's creation time and peak-RSS growth (1 error bit).
// Usage: vision_benchmark [--json FILE] [benchmark flags]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <random>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "plantshadow/vision/apriltag_detector.h"
#include "plantshadow/vision/synthetic_tag.h"
#include "plantshadow/vision/tag_image.h"

namespace plantshadow {
namespace {

struct Truth {
  int id;
  Eigen::Matrix<double, 2, 4> corners;
};

struct Frame1080 {
  cv::Mat image;
  std::vector<Truth> truth;
};

const Frame1080& TestFrame() {
  static const Frame1080 frame = [] {
    Frame1080 f;
    f.image = cv::Mat(1080, 1920, CV_8UC1, cv::Scalar(120));
    cv::RNG noise(3);
    cv::Mat n(1080, 1920, CV_16SC1);
    noise.fill(n, cv::RNG::NORMAL, 0, 2.0);
    std::mt19937 rng(11);
    const double sizes[6] = {60, 90, 120, 150, 180, 200};
    for (int i = 0; i < 6; ++i) {
      Truth t;
      t.id = 100 + 997 * i;
      const Eigen::Vector2d c(250.0 + 300.0 * i + 0.37 * i, 300.0 + 450.0 * (i % 2) + 0.21 * i);
      const double angle = 0.5 * i - 1.2, tilt = 0.05 * (i % 3);
      const double a[4] = {-1, 1, 1, -1}, b[4] = {1, 1, -1, -1};
      for (int k = 0; k < 4; ++k) {
        const double w = 1.0 + tilt * a[k];
        t.corners.col(k) = c + 0.5 * sizes[i] *
                                   Eigen::Vector2d((std::cos(angle) * a[k] - std::sin(angle) * b[k]) / w,
                                                   (std::sin(angle) * a[k] + std::cos(angle) * b[k]) / w);
      }
      DrawTagSupersampled(f.image, RenderTagImage("tagStandard52h13", t.id).value(),
                          ImageFromCellForQuad(10, 6, t.corners), 8);
      f.truth.push_back(t);
    }
    cv::Mat noisy;
    f.image.convertTo(noisy, CV_16SC1);
    noisy += n;
    noisy.convertTo(f.image, CV_8UC1);
    return f;
  }();
  return frame;
}

// A square region 1.6x the tag's printed square around each tag.
DetectRequest RegionsAroundTags() {
  DetectRequest request;
  for (const Truth& t : TestFrame().truth) {
    const Eigen::Vector2d c = t.corners.rowwise().mean();
    const double half = 0.8 * (10.0 / 6.0) * (t.corners.col(1) - t.corners.col(0)).norm();
    request.regions.emplace_back(static_cast<int>(c.x() - half), static_cast<int>(c.y() - half),
                                 static_cast<int>(2 * half), static_cast<int>(2 * half));
  }
  return request;
}

// Checks a detector against the truth; returns the max corner error or -1.
double CheckDetections(const AprilTagDetector& detector, const DetectRequest& request) {
  const Frame1080& f = TestFrame();
  auto det = detector.Detect(f.image, request);
  if (!det.ok() || det->size() != f.truth.size()) return -1;
  double max_err = 0;
  for (const auto& t : f.truth) {
    const TagDetection* found = nullptr;
    for (const auto& d : *det) {
      if (d.id == t.id) found = &d;
    }
    if (found == nullptr) return -1;
    for (int k = 0; k < 4; ++k) max_err = std::max(max_err, (found->corners[static_cast<size_t>(k)] - t.corners.col(k)).norm());
  }
  return max_err;
}

struct Config {
  const char* name;
  double decimate;
  int nthreads;
  bool subpixel;
  int min_white_black_diff;
  bool regions;
};
constexpr Config kConfigs[] = {
    {"decimate1_threads2", 1.0, 2, true, 20, false},
    {"decimate2_threads1", 2.0, 1, true, 20, false},
    {"decimate2_threads2", 2.0, 2, true, 20, false},
    {"decimate3_threads2", 3.0, 2, true, 20, false},
    {"decimate2_threads2_libapriltag_edges_only", 2.0, 2, false, 20, false},
    {"decimate2_threads2_libapriltag_threshold_default_5", 2.0, 2, true, 5, false},
    {"decimate2_threads2_regions_around_tags", 2.0, 2, true, 20, true},
};

AprilTagDetector& DetectorFor(const Config& c) {
  static std::map<std::string, std::unique_ptr<AprilTagDetector>> cache;
  auto& slot = cache[c.name];
  if (!slot) {
    AprilTagDetectorOptions o;
    o.quad_decimate = c.decimate;
    o.nthreads = c.nthreads;
    o.subpixel_edges = c.subpixel;
    o.min_white_black_diff = c.min_white_black_diff;
    slot = std::make_unique<AprilTagDetector>(AprilTagDetector::Create(o).value());
  }
  return *slot;
}

void BM_Detect1080p(benchmark::State& state) {
  const Config& c = kConfigs[state.range(0)];
  state.SetLabel(c.name);
  AprilTagDetector& detector = DetectorFor(c);
  const DetectRequest request = c.regions ? RegionsAroundTags() : DetectRequest{};
  const double err = CheckDetections(detector, request);
  state.counters["max_corner_error_px"] = err;
  if (err < 0 || err > 0.3) {
    state.SkipWithError("detections do not match the truth (missing tag or corner error > 0.3 px)");
    return;
  }
  const cv::Mat& image = TestFrame().image;
  for (auto _ : state) {
    auto det = detector.Detect(image, request);
    benchmark::DoNotOptimize(det);
  }
}
BENCHMARK(BM_Detect1080p)->DenseRange(0, static_cast<int>(std::size(kConfigs)) - 1)->Unit(benchmark::kMillisecond)->UseRealTime();

long PeakRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace
}  // namespace plantshadow

int main(int argc, char** argv) {
  using namespace plantshadow;
  std::string json_file;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--json" && i + 1 < argc) {
      json_file = argv[++i];
    } else {
      args.push_back(argv[i]);
    }
  }
  // Detector creation first, in a fresh process, so peak RSS growth is its own.
  const long rss_before = PeakRssKb();
  const auto t0 = std::chrono::steady_clock::now();
  auto created = AprilTagDetector::Create(AprilTagDetectorOptions{});
  const double create_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long rss_after = PeakRssKb();
  const double rss_growth_mb = static_cast<double>(rss_after - rss_before) / 1024.0;
  if (!created.ok()) {
    std::cerr << created.error().ToString() << "\n";
    return 1;
  }
  std::cout << "detector creation (tagStandard52h13, 1 error bit): " << create_s << " s, peak RSS +"
            << rss_growth_mb << " MB\n";
  int n = static_cast<int>(args.size());
  if (!json_file.empty()) {
    static std::string out = "--benchmark_out=" + json_file;
    static std::string fmt = "--benchmark_out_format=json";
    args.push_back(out.data());
    args.push_back(fmt.data());
    n += 2;
  }
  benchmark::Initialize(&n, args.data());
  benchmark::AddCustomContext("detector_create_s", std::to_string(create_s));
  benchmark::AddCustomContext("detector_create_peak_rss_mb", std::to_string(rss_growth_mb));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
