#include "plantshadow/vision/apriltag_detector.h"

#include <apriltag/apriltag.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <mutex>
#include <set>
#include <utility>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "plantshadow/vision/edge_refinement.h"
#include "plantshadow/vision/image_check.h"
#include "plantshadow/vision/synthetic_tag.h"
#include "plantshadow/vision/tag_family.h"

namespace plantshadow {
namespace {

// libapriltag puts pixel centres at +0.5; ours are at integers.
constexpr double kPixelCentreShift = -0.5;
// Regions smaller than this (after clipping) hold no detectable tag.
constexpr int kMinRegionPx = 8;
// Two detections of one id closer than this are one tag seen from two regions.
constexpr double kSameTagPx = 1.0;

// Pixels of the full image per threshold tile of libapriltag 3.3's quad search:
// tiles are 4 px of the decimated image; decimation 1.5 maps 3 px to 2, any
// other factor is truncated to an integer (image_u8_decimate).
int TileGridPx(double decimate) {
  if (decimate == 1.5) return 12;
  return 4 * std::max(1, static_cast<int>(decimate));
}

// libapriltag's detections of an image whose pixel (0, 0) is pixel `offset` of
// `grey`, in our types and pixel convention, appended to `out`.
// How a frame is searched and refined.
struct RegionSettings {
  int min_white_black_diff = 20;
  double min_edge_contrast = 10.0;  // grey levels, of the edge fit (edge_refinement.h)
};

void ConvertDetections(zarray_t* detections, const Eigen::Vector2d& offset, const cv::Mat& grey,
                       const AprilTagDetectorOptions& options, const std::array<float, 256>* to_linear,
                       const RegionSettings& settings, std::vector<TagDetection>& out) {
  const Eigen::Vector2d shift_px = offset + Eigen::Vector2d::Constant(kPixelCentreShift);
  Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
  shift(0, 2) = shift_px.x();
  shift(1, 2) = shift_px.y();
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    if (det->decision_margin < options.min_decision_margin) continue;
    TagDetection d;
    d.id = det->id;
    d.family = det->family->name;
    d.hamming = det->hamming;
    d.decision_margin = det->decision_margin;
    d.centre = Eigen::Vector2d(det->c[0], det->c[1]) + shift_px;
    for (int k = 0; k < 4; ++k) {
      d.corners[static_cast<size_t>(k)] = Eigen::Vector2d(det->p[k][0], det->p[k][1]) + shift_px;
    }
    Eigen::Matrix3d h;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) h(r, c) = MATD_EL(det->H, r, c);
    }
    h = shift * h;
    d.homography = h / h(2, 2);
    // On the whole image, so a tag near a region's border is fitted as in a full-frame detection.
    if (options.subpixel_edges &&
        RefineQuadEdges(grey, det->family->width_at_border, d.corners, settings.min_edge_contrast, to_linear)) {
      Eigen::Matrix<double, 2, 4> ideal, refined;
      ideal << -1, 1, 1, -1, 1, 1, -1, -1;
      for (int k = 0; k < 4; ++k) refined.col(k) = d.corners[static_cast<size_t>(k)];
      d.homography = HomographyFromFourPoints(ideal, refined);
      d.centre = (d.homography * Eigen::Vector3d(0, 0, 1)).hnormalized();
    }
    out.push_back(std::move(d));
  }
}

int ErrorBitsFor(const AprilTagDetectorOptions& options, const TagFamilyLayout& layout) {
  return options.error_bits == kFamilyErrorBits ? DefaultErrorBits(layout) : options.error_bits;
}

}  // namespace

int AdaptiveWhiteBlackDiff(const cv::Mat& grey, double decimate, int floor, int ceiling) {
  PS_CHECK(grey.type() == CV_8UC1 && decimate >= 1.0 && floor <= ceiling, "AdaptiveWhiteBlackDiff preconditions");
  // libapriltag's integer decimation samples every step-th pixel (1.5 averages; sampling is close enough here).
  const int step = std::max(1, static_cast<int>(decimate));
  const int tile = 4 * step;  // full-image pixels per tile
  const int tw = grey.cols / tile, th = grey.rows / tile;
  if (tw < 3 || th < 3) return ceiling;
  cv::Mat1b lo(th, tw), hi(th, tw);
  for (int ty = 0; ty < th; ++ty) {
    for (int tx = 0; tx < tw; ++tx) {
      unsigned char mn = 255, mx = 0;
      for (int y = ty * tile; y < (ty + 1) * tile; y += step) {
        const unsigned char* row = grey.ptr<unsigned char>(y);
        for (int x = tx * tile; x < (tx + 1) * tile; x += step) {
          mn = std::min(mn, row[x]);
          mx = std::max(mx, row[x]);
        }
      }
      lo(ty, tx) = mn;
      hi(ty, tx) = mx;
    }
  }
  cv::Mat1b lo3, hi3;
  cv::erode(lo, lo3, cv::Mat());  // 3 x 3 minimum
  cv::dilate(hi, hi3, cv::Mat());
  std::vector<int> spans;
  spans.reserve(static_cast<size_t>(tw * th));
  for (int ty = 0; ty < th; ++ty) {
    for (int tx = 0; tx < tw; ++tx) spans.push_back(hi3(ty, tx) - lo3(ty, tx));
  }
  const auto mid = spans.begin() + static_cast<std::ptrdiff_t>(spans.size() / 2);
  std::nth_element(spans.begin(), mid, spans.end());
  return std::clamp(static_cast<int>(std::ceil(1.5 * *mid)), floor, ceiling);
}

Status AprilTagDetectorOptions::Check() const {
  if (families.empty()) return MakeError(ErrorCode::kInvalidArgument, "detector options: no tag family given");
  std::set<std::string> seen;
  for (const auto& name : families) {
    if (!seen.insert(name).second) {
      return MakeError(ErrorCode::kInvalidArgument, "detector options: family '" + name + "' given twice");
    }
    auto layout = GetTagFamilyLayout(name);
    if (!layout.ok()) return layout.error().WithContext("detector options");
    const int bits = ErrorBitsFor(*this, *layout);
    if (bits < 0 || bits > 3 || 2 * bits >= layout->min_hamming) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "detector options: error_bits = " + std::to_string(error_bits) + " for family " + name +
                           " (expected 0..3 and at most " + std::to_string((layout->min_hamming - 1) / 2) +
                           ", half its minimum Hamming distance " + std::to_string(layout->min_hamming) + ")");
    }
    // Before the table is built: libapriltag's own size arithmetic overflows.
    if (Status table = CheckDecodeTableSize(*layout, bits); !table.ok()) {
      return table.error().WithContext("detector options");
    }
  }
  if (!(quad_decimate >= 1.0) || !std::isfinite(quad_decimate)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "detector options: quad_decimate = " + std::to_string(quad_decimate) + " (expected >= 1)");
  }
  if (!std::isfinite(quad_sigma) || std::abs(quad_sigma) > 20.0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "detector options: quad_sigma = " + std::to_string(quad_sigma) + " (expected -20..20 pixels)");
  }
  if (nthreads < 1 || nthreads > 256) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "detector options: nthreads = " + std::to_string(nthreads) + " (expected 1..256)");
  }
  if (!(decode_sharpening >= 0.0) || !std::isfinite(decode_sharpening)) {
    return MakeError(ErrorCode::kInvalidArgument, "detector options: decode_sharpening = " +
                                                      std::to_string(decode_sharpening) + " (expected >= 0)");
  }
  if (!(min_decision_margin >= 0.0) || !std::isfinite(min_decision_margin)) {
    return MakeError(ErrorCode::kInvalidArgument, "detector options: min_decision_margin = " +
                                                      std::to_string(min_decision_margin) + " (expected >= 0)");
  }
  if (min_white_black_diff < 0 || min_white_black_diff > 255) {
    return MakeError(ErrorCode::kInvalidArgument, "detector options: min_white_black_diff = " +
                                                      std::to_string(min_white_black_diff) +
                                                      " (expected 0..255 grey levels)");
  }
  if (min_white_black_diff_floor < 0 || min_white_black_diff_floor > min_white_black_diff) {
    return MakeError(ErrorCode::kInvalidArgument, "detector options: min_white_black_diff_floor = " +
                                                      std::to_string(min_white_black_diff_floor) +
                                                      " (expected 0..min_white_black_diff)");
  }
  if (Status r = response.Check(); !r.ok()) return r.error().WithContext("detector options");
  return Status::Ok();
}

namespace {

// The regions libapriltag searches: the whole frame, or the request's regions
// clipped to it (smaller than min_region_px: left out), each origin widened onto
// the full frame's tile grid, so that libapriltag sees the tag's pixels in the
// same decimation phase and threshold tiles as in a full-frame detection and
// fits the same quad.
std::vector<cv::Rect> SearchRegions(const cv::Size& size, const DetectRequest& request, double decimate,
                                    int min_region_px) {
  const cv::Rect whole(0, 0, size.width, size.height);
  if (request.regions.empty()) return {whole};
  std::vector<cv::Rect> regions;
  const int grid = TileGridPx(decimate);
  for (const cv::Rect& r : request.regions) {
    cv::Rect clipped = r & whole;
    if (clipped.width < min_region_px || clipped.height < min_region_px) continue;
    const int x0 = clipped.x / grid * grid, y0 = clipped.y / grid * grid;
    regions.push_back(cv::Rect(x0, y0, clipped.x + clipped.width - x0, clipped.y + clipped.height - y0));
  }
  return regions;
}

// The same tag found again by a later, overlapping region: keep the earlier one.
void DropTagsSeenInEarlierRegions(size_t first_of_region, std::vector<TagDetection>* out) {
  std::vector<TagDetection>& all = *out;
  std::vector<TagDetection> kept(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(first_of_region));
  for (size_t i = first_of_region; i < all.size(); ++i) {
    bool duplicate = false;
    for (size_t j = 0; j < first_of_region && !duplicate; ++j) {
      duplicate = all[j].family == all[i].family && all[j].id == all[i].id &&
                  (all[j].centre - all[i].centre).norm() < kSameTagPx;
    }
    if (!duplicate) kept.push_back(std::move(all[i]));
  }
  all = std::move(kept);
}

}  // namespace

Status DetectRequest::Check() const {
  if (quad_decimate != 0.0 && (!(quad_decimate >= 1.0) || !std::isfinite(quad_decimate))) {
    return MakeError(ErrorCode::kInvalidArgument, "detect request: quad_decimate = " +
                                                      std::to_string(quad_decimate) +
                                                      " (expected >= 1, or 0 for the detector's)");
  }
  for (size_t i = 0; i < regions.size(); ++i) {
    if (regions[i].width < 0 || regions[i].height < 0) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "detect request: regions[" + std::to_string(i) + "] has a negative size " +
                           std::to_string(regions[i].width) + " x " + std::to_string(regions[i].height));
    }
  }
  return Status::Ok();
}

struct AprilTagDetector::Impl {
  AprilTagDetectorOptions options;
  std::vector<TagFamily> families;  // must outlive `detector`
  std::array<float, 256> to_linear{};  // options.response's decode table
  bool linearise = false;              // response is not linear
  apriltag_detector_t* detector = nullptr;
  std::mutex mutex;

  ~Impl() {
    // Destroying the detector frees the families' decode tables (fam->impl);
    // the families themselves go afterwards.
    if (detector != nullptr) apriltag_detector_destroy(detector);
  }
};

AprilTagDetector::AprilTagDetector(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AprilTagDetector::AprilTagDetector(AprilTagDetector&&) noexcept = default;
AprilTagDetector& AprilTagDetector::operator=(AprilTagDetector&&) noexcept = default;
AprilTagDetector::~AprilTagDetector() = default;

const AprilTagDetectorOptions& AprilTagDetector::options() const {
  PS_CHECK(impl_ != nullptr, "AprilTagDetector used after move");
  return impl_->options;
}

Result<AprilTagDetector> AprilTagDetector::Create(const AprilTagDetectorOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->to_linear = options.response.DecodeTable255();
  impl->linearise = options.response.kind != CameraResponse::Kind::kLinear;
  for (const auto& name : options.families) {
    auto family = TagFamily::Create(name);
    if (!family.ok()) return family.error();
    impl->families.push_back(std::move(family).value());
  }
  impl->detector = apriltag_detector_create();
  if (impl->detector == nullptr) return MakeError(ErrorCode::kInternal, "libapriltag could not create a detector");
  apriltag_detector_t* td = impl->detector;
  td->quad_decimate = static_cast<float>(options.quad_decimate);
  td->quad_sigma = static_cast<float>(options.quad_sigma);
  td->nthreads = options.nthreads;
  td->refine_edges = options.refine_edges;
  td->decode_sharpening = options.decode_sharpening;
  td->qtp.min_white_black_diff = options.min_white_black_diff;
  td->debug = false;
  for (auto& family : impl->families) {
    errno = 0;
    const int bits = ErrorBitsFor(options, family.layout());
    apriltag_detector_add_family_bits(td, family.native(), bits);
    if (family.native()->impl == nullptr) {
      // libapriltag leaves impl unset when calloc of the decode table fails.
      return MakeError(ErrorCode::kInternal, "out of memory building the decode table of family " +
                                                 family.layout().name + " with " + std::to_string(bits) +
                                                 " error bits; use fewer error bits");
    }
  }
  return AprilTagDetector(std::move(impl));
}

Result<std::vector<TagDetection>> AprilTagDetector::Detect(const cv::Mat& image) const {
  return Detect(image, DetectRequest{});
}

Result<std::vector<TagDetection>> AprilTagDetector::Detect(const cv::Mat& image, const DetectRequest& request) const {
  PS_CHECK(impl_ != nullptr, "AprilTagDetector used after move");
  if (image.empty()) return MakeError(ErrorCode::kInvalidArgument, "AprilTag detection: empty image");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "AprilTag detection: image type " + cv::typeToString(image.type()) +
                         " (expected 8-bit grey CV_8UC1 or BGR CV_8UC3)");
  }
  PS_RETURN_IF_ERROR(request.Check());
  const double decimate = request.quad_decimate > 0.0 ? request.quad_decimate : impl_->options.quad_decimate;
  // libapriltag crashes on images <= 3 px high (after decimation): never hand it one.
  if (Status size = CheckDetectableImage(image, decimate); !size.ok()) {
    return size.error().WithContext("AprilTag detection");
  }
  const int min_region_px =
      std::max(kMinRegionPx, static_cast<int>(std::ceil(kMinQuadSearchPx * QuadSearchFactor(decimate))));
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;  // no copy
  }
  const std::vector<cv::Rect> regions = SearchRegions(grey.size(), request, decimate, min_region_px);

  // One threshold for the whole frame, so a region sees the tiles a full-frame detection sees.
  RegionSettings settings;
  settings.min_white_black_diff = impl_->options.min_white_black_diff;
  if (impl_->options.adaptive_threshold) {
    settings.min_white_black_diff = AdaptiveWhiteBlackDiff(
        grey, decimate, impl_->options.min_white_black_diff_floor, impl_->options.min_white_black_diff);
  }
  // The edge fit's contrast test follows the threshold (10 grey levels at 20, as before).
  settings.min_edge_contrast = std::max(2.5, 0.5 * settings.min_white_black_diff);
  std::vector<TagDetection> out;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    apriltag_detector_t* td = impl_->detector;
    td->quad_decimate = static_cast<float>(decimate);
    td->qtp.min_white_black_diff = settings.min_white_black_diff;
    for (const cv::Rect& region : regions) {
      // A view into the grey image (same stride): no copy.
      // libapriltag reads, never writes, the input image; its API is not const-correct.
      image_u8_t im{region.width, region.height, static_cast<int32_t>(grey.step[0]),
                    const_cast<uint8_t*>(grey.ptr<uint8_t>(region.y) + region.x)};
      errno = 0;
      zarray_t* detections = apriltag_detector_detect(td, &im);
      if (detections == nullptr) {
        return MakeError(ErrorCode::kInternal, "libapriltag detection failed (errno " + std::to_string(errno) + ")");
      }
      const size_t first_of_region = out.size();
      ConvertDetections(detections, Eigen::Vector2d(region.x, region.y), grey, impl_->options,
                        impl_->linearise ? &impl_->to_linear : nullptr, settings, out);
      apriltag_detections_destroy(detections);
      if (regions.size() > 1) DropTagsSeenInEarlierRegions(first_of_region, &out);
    }
  }
  std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) {
    if (a.family != b.family) return a.family < b.family;
    if (a.id != b.id) return a.id < b.id;
    return a.centre.x() < b.centre.x();
  });
  return out;
}

}  // namespace plantshadow
