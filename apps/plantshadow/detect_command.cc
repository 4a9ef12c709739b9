// `plantshadow detect IMAGE... [--family F]... [--json] [--bits N] [--decimate D] [--response R]`:
// AprilTag detections of image files (vision/apriltag_detector.h), a table by
// default or JSON with --json:
//   [{"file", "width", "height", "detections": [{"id", "family", "hamming",
//     "decision_margin", "centre": [u, v], "corners": [[u, v] x4],
//     "homography": [[3] x3]}]}]   (pixels, integer pixel centres)
// A file that cannot be read or is no image is reported by name; the others
// are still processed, and the exit code is then 1.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command.h"
#include "plantshadow/vision/apriltag_detector.h"
#include "plantshadow/vision/image_check.h"

namespace plantshadow::cli {
namespace {

struct DetectArgs {
  std::vector<std::string> images;
  std::vector<std::string> families;
  bool json = false;
  int bits = kFamilyErrorBits;  // each family's default (vision/tag_family.h DefaultErrorBits)
  double decimate = 2.0;
  std::string response = "srgb";
};

nlohmann::json ToJson(const TagDetection& d) {
  nlohmann::json corners = nlohmann::json::array();
  for (const auto& c : d.corners) corners.push_back({c.x(), c.y()});
  nlohmann::json h = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) h.push_back({d.homography(r, 0), d.homography(r, 1), d.homography(r, 2)});
  return {{"id", d.id},
          {"family", d.family},
          {"hamming", d.hamming},
          {"decision_margin", d.decision_margin},
          {"centre", {d.centre.x(), d.centre.y()}},
          {"corners", corners},
          {"homography", h}};
}

int RunDetect(const DetectArgs& args) {
  AprilTagDetectorOptions options;
  if (!args.families.empty()) options.families = args.families;
  options.error_bits = args.bits;
  options.quad_decimate = args.decimate;
  auto response = ParseCameraResponse(args.response);
  if (!response.ok()) return Fail("--response: " + response.error().message);
  options.response = *response;
  auto detector = AprilTagDetector::Create(options);
  if (!detector.ok()) return Fail(detector.error().ToString());
  int exit_code = 0;
  nlohmann::json out = nlohmann::json::array();
  for (const auto& file : args.images) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.is_open()) {
      exit_code = Fail(file + ": cannot be read (missing or unreadable)");
      continue;
    }
    // Size limits, truncation and the declared size checked (vision/image_check.h).
    auto decoded = DecodeImage(bytes, true, file);
    if (!decoded.ok()) {
      exit_code = Fail(decoded.error().ToString());
      continue;
    }
    const cv::Mat& image = *decoded;
    auto detections = detector->Detect(image);
    if (!detections.ok()) {
      exit_code = Fail(file + ": " + detections.error().ToString());
      continue;
    }
    if (args.json) {
      nlohmann::json entry = {{"file", file}, {"width", image.cols}, {"height", image.rows}};
      entry["detections"] = nlohmann::json::array();
      for (const auto& d : *detections) entry["detections"].push_back(ToJson(d));
      out.push_back(entry);
      continue;
    }
    std::cout << file << " (" << image.cols << "x" << image.rows << "): " << detections->size()
              << " detection(s)\n";
    if (detections->empty()) continue;
    std::cout << "  " << std::left << std::setw(18) << "family" << std::right << std::setw(7) << "id"
              << std::setw(5) << "ham" << std::setw(9) << "margin" << std::setw(11) << "centre u" << std::setw(11)
              << "centre v" << "  corners (u v)\n";
    for (const auto& d : *detections) {
      std::ostringstream corners;
      corners << std::fixed << std::setprecision(2);
      for (const auto& c : d.corners) corners << " (" << c.x() << " " << c.y() << ")";
      std::cout << "  " << std::left << std::setw(18) << d.family << std::right << std::setw(7) << d.id
                << std::setw(5) << d.hamming << std::fixed << std::setprecision(1) << std::setw(9)
                << d.decision_margin << std::setprecision(2) << std::setw(11) << d.centre.x() << std::setw(11)
                << d.centre.y() << " " << corners.str() << "\n";
    }
  }
  if (args.json) std::cout << out.dump(2) << "\n";
  return exit_code;
}

RunFn SetupDetect(CLI::App& sub) {
  auto args = std::make_shared<DetectArgs>();
  sub.add_option("images", args->images, "Image files (PNG, JPEG, ...)")->required();
  sub.add_option("--family", args->families, "Tag family (repeatable; default tagStandard52h13)");
  sub.add_flag("--json", args->json, "Print JSON instead of a table");
  sub.add_option("--bits", args->bits,
                 "Error bits corrected (0..3; default -1: per family, 2 where the table is small, 1 for 52h13)")
      ->capture_default_str();
  sub.add_option("--response", args->response, "Camera response of the images: srgb, linear or \"gamma G\"")
      ->capture_default_str();
  sub.add_option("--decimate", args->decimate, "Quad search decimation (>= 1)")->capture_default_str();
  return [args] { return RunDetect(*args); };
}

}  // namespace

PLANTSHADOW_COMMAND(detect, "detect", "Detect AprilTags in image files", SetupDetect);

}  // namespace plantshadow::cli
