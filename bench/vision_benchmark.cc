// AprilTag detection on a 1920x1080 frame with six tagStandard52h13 tags
// (quads 60..200 px, rotated, tilted), anti-aliased (vision/synthetic_tag.h).
// Before timing, every configuration must find all six tags with the right
// ids and corners within 0.3 px of the truth; otherwise the benchmark fails.
// Configurations: decimation, threads, our sub-pixel fit, libapriltag's own
// threshold default (min_white_black_diff 5, against our 20), and regions of
// interest (one 1.6x square around each tag, as a scan that predicts its tags
// would ask). Also reports the detector's creation time and peak-RSS growth (1 error bit).
//
// Image sets (first, from the same run): frames of one tag each from an
// independent renderer (testing/independent_tag_render.h: exact pinhole,
// supersampled coverage, blur and noise in linear light, then the camera's
// response and JPEG), 24 tags per set and family, quads 40..120 px, tilted up
// to 35 degrees. For our detector (linearising with the set's response, as its
// camera profile states it), for ours as it was before (edge fit on the encoded
// grey levels, fixed threshold 20) and for plain libapriltag at its defaults with
// the same error bits: recall (right id found) and the worst-corner error of
// each found tag (median, 90 %, max; signed mean of the outward offset), and the
// RMS error of a single corner (the corner noise an error model should use).
// The check first: on the linear set our detector must find every tag with a
// median worst-corner error below 0.15 px, else the benchmark fails.
// Usage: vision_benchmark [--json FILE] [--image-sets-only] [benchmark flags]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <random>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>
#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "plantshadow/testing/independent_tag_render.h"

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

// ---- Image sets from the independent renderer -------------------------------

struct ImageSet {
  std::string name;
  independent::Imaging imaging;
  independent::Lighting lighting;
};

// Lighting whose ink and paper encode to mid-grey -+ contrast / 2 grey levels.
independent::Lighting LowContrast(independent::Response response, double grey_levels) {
  independent::Lighting l;
  l.background = independent::DecodeResponse(response, 128.0 / 255.0);
  l.paper = independent::DecodeResponse(response, (128.0 + 0.5 * grey_levels) / 255.0);
  l.ink = independent::DecodeResponse(response, (128.0 - 0.5 * grey_levels) / 255.0);
  return l;
}

std::vector<ImageSet> ImageSets() {
  using independent::Response;
  auto make = [](std::string name, Response response, double blur, double motion = 0.0) {
    ImageSet s;
    s.name = std::move(name);
    s.imaging.response = response;
    s.imaging.blur_sigma_px = blur;
    s.imaging.motion_px = motion;
    return s;
  };
  std::vector<ImageSet> sets = {
      make("linear_blur0.6", Response::kLinear, 0.6),       make("gamma_blur0.5", Response::kGamma22, 0.5),
      make("gamma_blur1", Response::kGamma22, 1.0),         make("gamma_blur2", Response::kGamma22, 2.0),
      make("srgb_blur1", Response::kSrgb, 1.0),             make("gamma_motion8", Response::kGamma22, 0.6, 8.0),
  };
  for (double c : {10.0, 12.0, 14.0}) {
    ImageSet s = make("gamma_blur1_contrast" + std::to_string(static_cast<int>(c)), Response::kGamma22, 1.0);
    s.lighting = LowContrast(Response::kGamma22, c);
    s.imaging.read_noise = 0.001;  // a dim, flat scene: about 0.5 grey levels of noise
    s.imaging.shot_noise = 0.002;
    sets.push_back(s);
  }
  ImageSet over = make("gamma_blur1_overexposed", Response::kGamma22, 1.0);
  over.lighting.exposure = 1.8;  // paper at 1.44 of full scale: clipped
  sets.push_back(over);
  return sets;
}

struct CornerStats {
  int tags = 0;
  int found = 0;
  int wrong_id = 0;
  std::vector<double> worst_px;
  double outward_sum_px = 0.0;
  double squared_sum_px2 = 0.0;  // of every corner's error, for the RMS corner error
  int outward_count = 0;
};

// Worst-corner error and outward offset (along the centre-to-corner direction).
void Score(const std::array<Eigen::Vector2d, 4>& truth, const std::array<Eigen::Vector2d, 4>& found,
           CornerStats& stats) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& c : truth) centre += 0.25 * c;
  double worst = 0.0;
  for (size_t k = 0; k < 4; ++k) {
    worst = std::max(worst, (found[k] - truth[k]).norm());
    stats.outward_sum_px += (found[k] - truth[k]).dot((truth[k] - centre).normalized());
    stats.squared_sum_px2 += (found[k] - truth[k]).squaredNorm();
    ++stats.outward_count;
  }
  stats.worst_px.push_back(worst);
}

struct FamilyUnderTest {
  std::string name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
  int error_bits;
};

// Plain libapriltag at its defaults (apriltag_detector_create), `bits` error bits.
class PlainLibapriltag {
 public:
  PlainLibapriltag(const FamilyUnderTest& f) : family_(f.create()), destroy_(f.destroy) {
    td_ = apriltag_detector_create();
    apriltag_detector_add_family_bits(td_, family_, f.error_bits);
  }
  ~PlainLibapriltag() {
    apriltag_detector_destroy(td_);
    destroy_(family_);
  }
  PlainLibapriltag(const PlainLibapriltag&) = delete;
  PlainLibapriltag& operator=(const PlainLibapriltag&) = delete;
  apriltag_family_t* family() const { return family_; }
  // Corners of tag `id` in our pixel convention (libapriltag's centres are at +0.5), if found.
  bool Find(const cv::Mat& grey, int id, std::array<Eigen::Vector2d, 4>* corners, int* wrong) const {
    image_u8_t im{grey.cols, grey.rows, static_cast<int32_t>(grey.step[0]), const_cast<uint8_t*>(grey.ptr<uint8_t>(0))};
    zarray_t* dets = apriltag_detector_detect(td_, &im);
    bool found = false;
    for (int i = 0; i < zarray_size(dets); ++i) {
      apriltag_detection_t* det = nullptr;
      zarray_get(dets, i, &det);
      if (det->id != id) {
        ++*wrong;
        continue;
      }
      found = true;
      for (size_t k = 0; k < 4; ++k) corners->at(k) = Eigen::Vector2d(det->p[k][0] - 0.5, det->p[k][1] - 0.5);
    }
    apriltag_detections_destroy(dets);
    return found;
  }

 private:
  apriltag_family_t* family_;
  void (*destroy_)(apriltag_family_t*);
  apriltag_detector_t* td_ = nullptr;
};

struct DetectorUnderTest {
  std::string name;
  const AprilTagDetector* ours = nullptr;
  const PlainLibapriltag* plain = nullptr;
};

// The response a camera profile would state for a set (vision/camera_response.h).
CameraResponse ResponseOf(independent::Response r) {
  switch (r) {
    case independent::Response::kLinear:
      return CameraResponse::Linear();
    case independent::Response::kGamma22:
      return CameraResponse::Gamma(2.2);
    case independent::Response::kSrgb:
      return CameraResponse::Srgb();
  }
  return CameraResponse::Srgb();
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto k = static_cast<size_t>(std::floor(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k)];
}

nlohmann::json RunImageSets(bool* check_ok) {
  constexpr int kTagsPerSet = 24;
  const FamilyUnderTest families[] = {
      {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy, 1},
      {"tag36h11", tag36h11_create, tag36h11_destroy, 2},
  };
  const independent::Pinhole cam;
  nlohmann::json out = nlohmann::json::array();
  *check_ok = true;
  std::printf("%-24s %-17s %-28s %7s %9s %9s %9s %9s %8s\n", "image set", "family", "detector", "recall",
              "median px", "p90 px", "max px", "outward", "rms px");
  for (const FamilyUnderTest& family : families) {
    AprilTagDetectorOptions options;
    options.families = {family.name};
    options.error_bits = family.error_bits;
    // Ours as before this change: the edge fit on the encoded grey levels, a fixed threshold of 20.
    AprilTagDetectorOptions before = options;
    before.response = CameraResponse::Linear();
    before.adaptive_threshold = false;
    const AprilTagDetector ours_before = AprilTagDetector::Create(before).value();
    const PlainLibapriltag plain(family);
    for (const ImageSet& set : ImageSets()) {
      // Ours with the set's camera response as its profile states it.
      options.response = ResponseOf(set.imaging.response);
      const AprilTagDetector ours = AprilTagDetector::Create(options).value();
      const std::vector<DetectorUnderTest> detectors = {
          {"ours", &ours, nullptr},
          {"ours_encoded_fit_threshold20", &ours_before, nullptr},
          {"libapriltag_default", nullptr, &plain},
      };
      std::vector<CornerStats> stats(detectors.size());
      std::mt19937_64 rng(0x5eed + std::hash<std::string>{}(set.name) % 1000);
      std::uniform_real_distribution<double> size_px(40.0, 120.0);
      for (int i = 0; i < kTagsPerSet; ++i) {
        const int id = static_cast<int>(rng() % static_cast<std::uint64_t>(plain.family()->ncodes));
        independent::Imaging imaging = set.imaging;
        imaging.motion_angle = M_PI * std::uniform_real_distribution<double>(0, 1)(rng);
        const independent::TagPose pose =
            independent::DrawPose(rng, cam, plain.family()->width_at_border, size_px(rng), 0.6);
        const independent::Rendered frame =
            independent::RenderTag(plain.family(), id, pose, cam, set.lighting, imaging, rng());
        for (size_t d = 0; d < detectors.size(); ++d) {
          CornerStats& s = stats[d];
          ++s.tags;
          std::array<Eigen::Vector2d, 4> corners;
          bool found = false;
          if (detectors[d].ours != nullptr) {
            const std::vector<TagDetection> detections = detectors[d].ours->Detect(frame.image).value();
            for (const TagDetection& det : detections) {
              if (det.id != id) {
                ++s.wrong_id;
                continue;
              }
              found = true;
              corners = det.corners;
            }
          } else {
            found = detectors[d].plain->Find(frame.image, id, &corners, &s.wrong_id);
          }
          if (!found) continue;
          ++s.found;
          Score(frame.corners, corners, s);
        }
      }
      for (size_t d = 0; d < detectors.size(); ++d) {
        const CornerStats& s = stats[d];
        const double median = Quantile(s.worst_px, 0.5), p90 = Quantile(s.worst_px, 0.9), max = Quantile(s.worst_px, 1.0);
        const double outward = s.outward_count > 0 ? s.outward_sum_px / s.outward_count : std::nan("");
        const double rms = s.outward_count > 0 ? std::sqrt(s.squared_sum_px2 / s.outward_count) : std::nan("");
        std::printf("%-24s %-17s %-28s %3d/%-3d %9.3f %9.3f %9.3f %+9.3f %8.3f%s\n", set.name.c_str(),
                    family.name.c_str(), detectors[d].name.c_str(), s.found, s.tags, median, p90, max, outward, rms,
                    s.wrong_id > 0 ? "  (wrong ids!)" : "");
        out.push_back({{"set", set.name}, {"family", family.name}, {"error_bits", family.error_bits},
                       {"detector", detectors[d].name}, {"found", s.found}, {"tags", s.tags},
                       {"wrong_id", s.wrong_id}, {"median_worst_corner_px", median}, {"p90_worst_corner_px", p90},
                       {"max_worst_corner_px", max}, {"mean_outward_px", outward},
                       {"rms_corner_px", rms}});
        if (set.name == "linear_blur0.6" && d == 0 &&
            (s.found != s.tags || !(median < 0.15) || s.wrong_id > 0)) {
          std::fprintf(stderr, "check failed: %s on %s: %d/%d found, median %.3f px\n", family.name.c_str(),
                       set.name.c_str(), s.found, s.tags, median);
          *check_ok = false;
        }
      }
    }
  }
  return out;
}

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
  bool image_sets_only = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--json" && i + 1 < argc) {
      json_file = argv[++i];
    } else if (std::string(argv[i]) == "--image-sets-only") {
      image_sets_only = true;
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
  bool check_ok = false;
  const nlohmann::json image_sets = RunImageSets(&check_ok);
  std::cout << "peak RSS after the image sets: " << static_cast<double>(PeakRssKb()) / 1024.0 << " MB\n";
  if (!check_ok) return 1;
  if (image_sets_only) {
    if (!json_file.empty()) {
      std::ofstream(json_file) << nlohmann::json{{"image_sets", image_sets}, {"peak_rss_mb", static_cast<double>(PeakRssKb()) / 1024.0}}.dump(1);
    }
    return 0;
  }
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
