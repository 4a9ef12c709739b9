// AprilTagDetector: one thin RAII wrapper over libapriltag 3.3 (AprilRobotics;
// Olson, ICRA 2011; Wang & Olson, IROS 2016; Krogius et al., IROS 2019).
//
// Contract:
// - Detect(image) finds the tags of the configured families in an 8-bit grey
//   (CV_8UC1) or BGR (CV_8UC3) image; BGR is converted with cv::cvtColor
//   (BGR2GRAY), so a grey image and its BGR copy give identical detections.
//   Other types, an empty image, one too small for the quad decimation or one
//   over kMaxImagePixels are a kInvalidArgument error (vision/image_check.h:
//   libapriltag itself crashes on images <= 3 px high).
// - Pixel convention: integer pixel centres (pixel (0,0) covers [-0.5, 0.5)^2),
//   as in geometry/bearing.h (cx = 959.5 for a 1920-wide centred principal
//   point). libapriltag itself puts pixel centres at +0.5 (its edge fit adds
//   0.5 to pixel indices, so pixel (0,0) covers [0, 1)^2); the wrapper
//   subtracts 0.5 from every corner and centre and folds the shift into H.
//   (Measured in apriltag_detector_test: without the shift the corners are
//   0.5 px off the rendered truth.)
// - Corner order (libapriltag's, counter-clockwise on screen): in the tag frame
//   T of plant/plant.h (+x right, +y up of the printed tag read upright, +z out
//   of the face), with e = quad edge (vision/tag_geometry.h):
//     corners[0] = (-e/2, -e/2)  bottom-left
//     corners[1] = (+e/2, -e/2)  bottom-right
//     corners[2] = (+e/2, +e/2)  top-right
//     corners[3] = (-e/2, +e/2)  top-left
//   i.e. counter-clockwise about T's +z.
// - homography H (libapriltag's): pixel ~ H * (a, b, 1)^T maps the ideal quad
//   square with corners (a, b) = (+-1, +-1) to pixels, corners[i] = H(a_i, b_i)
//   with (a_i, b_i) = (-1,+1), (+1,+1), (+1,-1), (-1,-1). Its b axis points DOWN
//   the printed tag (along the bitmap's rows): (a, b) = (2 x / e, -2 y / e) for a
//   point (x, y) of the tag frame T. H is normalised to H(2,2) = 1.
// - With subpixel_edges (default) the corners are refined by our own edge fit
//   and H is recomputed through the four refined corners (same orientation).
// - Detections are sorted by (family, id, then x of the centre); a tag seen
//   twice is reported twice.
// - Detect(image, request) overrides per call what a caller knows about the
//   frame (DetectRequest below): the quad decimation (1 finds quads down to
//   about 11 px, 2 down to about 14 px, at about 3x less CPU) and the regions
//   of interest to search. A tag whose printed square's bounding box lies
//   inside a region with two threshold tiles (8 x decimation px) to spare is
//   found as in a full-frame detection, with the same corners up to small
//   differences of libapriltag's quad fit (in the 202 tags of the paper-line
//   scans' frames: median 5e-7 px, max 0.004 px, on quads of 21 px; up to
//   0.05 px on small blurred quads, apriltag_detector_test). Nothing outside
//   every region is reported; a tag across a region's border may or may not
//   be. A tag found in two overlapping regions is reported once.
//   Detect(image) is Detect(image, {}).
// - Speed (bench/sim_benchmark, 1920x1080 frames of the scans on paper-line):
//   the quad search's cost is dominated by connected components of sensor
//   noise; min_white_black_diff (below) skips low-contrast tiles, which took
//   full-frame detection from 38 ms to about 4 ms CPU without losing a tag;
//   adaptive_threshold (default) sets it per call and region from the frame's noise.
// - Camera response: the sub-pixel edge fit samples the image through
//   options.response's decode table (linear light); libapriltag's own quad
//   search and decoding see the frame as it is.
// - Threads: libapriltag's detector is not reentrant. Detect() holds a mutex,
//   so calls from several threads are safe but run one at a time; inside one
//   call libapriltag uses `nthreads` worker threads. Create one detector per
//   process and reuse it: building the decode tables is the expensive part
//   (tagStandard52h13: 1 error bit about 0.4 s and 141 MB; 2 bits 6.2 GB and
//   26 s, which is why it gets 1 by default and tag36h11 2: DefaultErrorBits,
//   vision/tag_family.h; see docs/DESIGN facts).
// - Movable, not copyable.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "plantshadow/core/error.h"
#include "plantshadow/vision/camera_response.h"

namespace plantshadow {

// error_bits value: each family's own default, DefaultErrorBits (vision/tag_family.h).
inline constexpr int kFamilyErrorBits = -1;

struct AprilTagDetectorOptions {
  std::vector<std::string> families = {"tagStandard52h13"};
  // Bit errors corrected per code (libapriltag's bits_corrected), 0..3 and at
  // most (min_hamming - 1) / 2 of every family, or kFamilyErrorBits: per family
  // the most, up to libapriltag's 2, whose decode table fits kDecodeTableBudgetBytes
  // (tag36h11, tagStandard41h12: 2; tagStandard52h13: 1, its 2-bit table is 6.3 GB).
  // Memory grows steeply with it; a decode table libapriltag cannot index or over
  // 8.6 GB is refused (CheckDecodeTableSize, vision/tag_family.h: tagCircle49h12 and
  // tagCustom48h12 with 3 bits, tagStandard52h13 with 3).
  int error_bits = kFamilyErrorBits;
  // Quad search on an image decimated by this factor (>= 1); edges are refined
  // on the full image when refine_edges is set.
  double quad_decimate = 2.0;
  // Gaussian blur sigma (pixels) of the quad-search image; negative sharpens, 0 off.
  double quad_sigma = 0.0;
  int nthreads = 2;
  // libapriltag's snapping of the quad to gradients; also decides some small
  // tags (off, 3 of 202 tags with quads of 15..20 px were lost in the scans' frames).
  bool refine_edges = true;
  double decode_sharpening = 0.25;
  // A 4x4-pixel tile of the quad-search image is thresholded only where its
  // 3x3-tile neighbourhood spans at least this many grey levels, else it is
  // left out (libapriltag's qtp.min_white_black_diff, whose own default is 5).
  // Sensor noise of sigma 2 grey levels (the virtual camera's) spans about 12
  // over a neighbourhood, so at 5 every flat wall and floor tile becomes a
  // speckle of components and the search costs 10x more (a noisier real camera
  // costs more time again, but finds the same tags). A printed tag's
  // black-white edge spans far more (no tag the scans see on paper-line is lost
  // even at 110; the test suite detects a tag of only 40 grey levels of
  // contrast under noise). 0..255. With adaptive_threshold the ceiling of the threshold.
  int min_white_black_diff = 20;
  // The threshold follows the frame's noise instead (AdaptiveWhiteBlackDiff below):
  // 1.5 x the median over the quad-search image of the 3x3-tile grey-level span
  // (flat areas, i.e. the noise), between min_white_black_diff_floor and
  // min_white_black_diff. A fixed 20 loses every tag of <= 14 grey levels of
  // contrast; on a clean frame this comes down to libapriltag's own 5 and finds
  // them, on the virtual camera's noisy frames it stays near 20 and as fast.
  bool adaptive_threshold = true;
  int min_white_black_diff_floor = 5;
  // The camera's response (vision/camera_response.h; a camera-profile setting):
  // the sub-pixel edge fit runs on the linearised image. Default sRGB, what IP
  // cameras deliver; linear for synthetic renderings in linear grey levels.
  CameraResponse response = CameraResponse::Srgb();
  // Detections with a smaller decision margin are dropped (0 keeps all).
  double min_decision_margin = 0.0;
  // Our own sub-pixel edge fit after libapriltag's (vision/edge_refinement.h):
  // corners, centre and homography then come from the refined edge lines.
  // libapriltag's own refinement samples at integer pixels and leaves up to
  // ~0.3 px of error; with this on, the test suite measures < 0.1 px.
  bool subpixel_edges = true;

  Status Check() const;
};

struct TagDetection {
  int id = -1;
  std::string family;
  int hamming = 0;               // bit errors corrected
  double decision_margin = 0.0;  // libapriltag's decode confidence, grey levels
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // pixels, H(0, 0)
  std::array<Eigen::Vector2d, 4> corners{};         // pixels, order above
  Eigen::Matrix3d homography = Eigen::Matrix3d::Identity();
};

// What one Detect call may override (see the contract above). Name every
// member in a designated initialiser (GCC 12's -Wmissing-field-initializers):
//   detector.Detect(frame, {.quad_decimate = 1.0, .regions = {}});
struct DetectRequest {
  // Quad search decimation for this call (>= 1); 0 keeps the detector's
  // options().quad_decimate.
  double quad_decimate = 0.0;
  // Pixel rectangles to search, clipped to the image; empty: the whole image.
  // A region whose clipped part is smaller than 8 x 8 px, or than
  // kMinQuadSearchPx quad-search pixels across (no tag fits), is
  // skipped. Each region's top-left corner is moved up and left onto the quad
  // search's tile grid (a multiple of 4 x decimation px, at most that much),
  // so libapriltag samples and tiles a tag inside as in the full frame.
  std::vector<cv::Rect> regions;

  Status Check() const;
};

// The adaptive threshold of a grey image (contract at adaptive_threshold): the
// quad-search image is `grey` sampled every `decimate` pixels (as libapriltag's
// integer decimation does), cut into 4 x 4 tiles; a tile's span is max - min over
// its 3 x 3 tile neighbourhood; the result is ceil(1.5 x median span) clamped to
// [floor, ceiling]. Images too small for one neighbourhood give the ceiling.
int AdaptiveWhiteBlackDiff(const cv::Mat& grey, double decimate, int floor, int ceiling);

class AprilTagDetector {
 public:
  static Result<AprilTagDetector> Create(const AprilTagDetectorOptions& options = {});

  AprilTagDetector(AprilTagDetector&&) noexcept;
  AprilTagDetector& operator=(AprilTagDetector&&) noexcept;
  AprilTagDetector(const AprilTagDetector&) = delete;
  AprilTagDetector& operator=(const AprilTagDetector&) = delete;
  ~AprilTagDetector();

  Result<std::vector<TagDetection>> Detect(const cv::Mat& image) const;
  Result<std::vector<TagDetection>> Detect(const cv::Mat& image, const DetectRequest& request) const;

  const AprilTagDetectorOptions& options() const;

 private:
  struct Impl;
  explicit AprilTagDetector(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace plantshadow
