#include "plantshadow/vision/apriltag_detector.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <apriltag/tag36h11.h>

#include "plantshadow/testing/independent_tag_render.h"
#include "plantshadow/vision/synthetic_tag.h"
#include "plantshadow/vision/tag_family.h"
#include "plantshadow/vision/tag_image.h"

namespace plantshadow {
namespace {

// One detector for the whole suite: building the decode table costs ~0.4 s.
const AprilTagDetector& Detector() {
  static AprilTagDetector* detector = [] {
    AprilTagDetectorOptions options;
    options.families = {"tagStandard52h13", "tag36h11"};
    options.response = CameraResponse::Linear();  // the synthetic scenes are linear grey levels
    auto d = AprilTagDetector::Create(options);
    EXPECT_TRUE(d.ok()) << d.error().ToString();
    return new AprilTagDetector(std::move(d).value());
  }();
  return *detector;
}

struct Scene {
  cv::Mat image;
  Eigen::Matrix<double, 2, 4> corners;  // true quad corners, detector order
  Eigen::Vector2d centre;               // true image of the quad centre
};

// A tag whose quad is a square of `quad_px` pixels centred at `centre`,
// rotated by `angle` and tilted by a perspective term.
Scene MakeScene(const std::string& family, int id, double quad_px, double angle, double tilt,
                Eigen::Vector2d centre, cv::Size size = cv::Size(400, 400), unsigned char background = 128) {
  Scene s;
  s.image = cv::Mat(size, CV_8UC1, cv::Scalar(background));
  // Ideal (a, b) in [-1,1]^2, b down the printed tag; a rotation, then a
  // perspective term along a, then scale and translation.
  const double a_i[4] = {-1, 1, 1, -1};
  const double b_i[4] = {1, 1, -1, -1};
  const double c = std::cos(angle), sn = std::sin(angle);
  for (int k = 0; k < 4; ++k) {
    const double w = 1.0 + tilt * a_i[k];
    const double x = (c * a_i[k] - sn * b_i[k]) / w;
    const double y = (sn * a_i[k] + c * b_i[k]) / w;
    s.corners.col(k) = centre + 0.5 * quad_px * Eigen::Vector2d(x, y);
  }
  auto bitmap = RenderTagImage(family, id);
  EXPECT_TRUE(bitmap.ok());
  auto layout = GetTagFamilyLayout(family);
  const Eigen::Matrix3d image_from_cell = ImageFromCellForQuad(layout->total_width, layout->width_at_border, s.corners);
  DrawTagSupersampled(s.image, *bitmap, image_from_cell, 8);
  const double mid = layout->total_width / 2.0;
  const Eigen::Vector3d p = image_from_cell * Eigen::Vector3d(mid, mid, 1);
  s.centre = p.hnormalized();
  return s;
}

double MaxCornerError(const TagDetection& d, const Scene& s) {
  double e = 0;
  for (int k = 0; k < 4; ++k) e = std::max(e, (d.corners[static_cast<size_t>(k)] - s.corners.col(k)).norm());
  return e;
}

// Sizes, rotations and perspective tilts: right id, corners and centre within
// 0.3 px of the rendered truth (quads >= 50 px), in libapriltag's corner order.
TEST(AprilTagDetectorTest, CornersWithinASubPixelOfTruth) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  int cases = 0;
  for (double quad_px : {50.0, 80.0, 140.0}) {
    for (double angle : {0.0, 0.7, 2.0, -2.6}) {
      for (double tilt : {0.0, 0.25}) {
        const int id = static_cast<int>(rng() % 48000);
        const Eigen::Vector2d centre(250 + jitter(rng), 250 + jitter(rng));
        Scene s = MakeScene("tagStandard52h13", id, quad_px, angle, tilt, centre, cv::Size(500, 500));
        auto det = Detector().Detect(s.image);
        ASSERT_TRUE(det.ok()) << det.error().ToString();
        ASSERT_EQ(det->size(), 1u) << "quad " << quad_px << " angle " << angle << " tilt " << tilt;
        const TagDetection& d = det->front();
        EXPECT_EQ(d.id, id);
        EXPECT_EQ(d.family, "tagStandard52h13");
        EXPECT_EQ(d.hamming, 0);
        EXPECT_GT(d.decision_margin, 20.0);
        // The brief asks for 0.3 px; with subpixel_edges the suite measures
        // max 0.062 px (libapriltag alone: max 0.315 px, rms 0.14 px).
        EXPECT_LT(MaxCornerError(d, s), 0.1) << "quad " << quad_px << " angle " << angle << " tilt " << tilt;
        EXPECT_LT((d.centre - s.centre).norm(), 0.1);
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 24);
}

TEST(AprilTagDetectorTest, HomographyMapsIdealSquareToCornersAndCentre) {
  Scene s = MakeScene("tagStandard52h13", 123, 100, 0.4, 0.2, {160.2, 140.9}, cv::Size(320, 300));
  auto det = Detector().Detect(s.image);
  ASSERT_TRUE(det.ok());
  ASSERT_EQ(det->size(), 1u);
  const TagDetection& d = det->front();
  const double a[4] = {-1, 1, 1, -1};
  const double b[4] = {1, 1, -1, -1};
  for (size_t k = 0; k < 4; ++k) {
    const Eigen::Vector2d p = (d.homography * Eigen::Vector3d(a[k], b[k], 1)).hnormalized();
    EXPECT_LT((p - d.corners[k]).norm(), 1e-6) << k;
  }
  EXPECT_LT(((d.homography * Eigen::Vector3d(0, 0, 1)).hnormalized() - d.centre).norm(), 1e-6);
  EXPECT_DOUBLE_EQ(d.homography(2, 2), 1.0);
  // Counter-clockwise on screen (image y down): negative signed area.
  double area2 = 0;
  for (size_t k = 0; k < 4; ++k) {
    const auto& p = d.corners[k];
    const auto& q = d.corners[(k + 1) % 4];
    area2 += p.x() * q.y() - q.x() * p.y();
  }
  EXPECT_LT(area2, 0);
}

TEST(AprilTagDetectorTest, UprightTagCornerZeroIsBottomLeft) {
  // No rotation: the printed tag is upright in the image, so corner 0 (tag
  // frame (-e/2, -e/2)) is bottom-left: smallest x, largest y.
  Scene s = MakeScene("tag36h11", 5, 90, 0.0, 0.0, {150, 150}, cv::Size(300, 300), 255);
  auto det = Detector().Detect(s.image);
  ASSERT_TRUE(det.ok());
  ASSERT_EQ(det->size(), 1u);
  const auto& c = det->front().corners;
  EXPECT_NEAR(c[0].x(), 105, 0.3);
  EXPECT_NEAR(c[0].y(), 195, 0.3);
  EXPECT_NEAR(c[1].x(), 195, 0.3);
  EXPECT_NEAR(c[1].y(), 195, 0.3);
  EXPECT_NEAR(c[2].x(), 195, 0.3);
  EXPECT_NEAR(c[2].y(), 105, 0.3);
  EXPECT_NEAR(c[3].x(), 105, 0.3);
  EXPECT_NEAR(c[3].y(), 105, 0.3);
  EXPECT_EQ(det->front().id, 5);
  EXPECT_EQ(det->front().family, "tag36h11");
}

TEST(AprilTagDetectorTest, NoTagNoDetection) {
  cv::Mat noise(240, 320, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat shapes(240, 320, CV_8UC1, cv::Scalar(200));
  cv::rectangle(shapes, cv::Rect(40, 40, 80, 80), cv::Scalar(0), cv::FILLED);  // a black square, no code
  cv::circle(shapes, cv::Point(220, 120), 50, cv::Scalar(30), cv::FILLED);
  for (const cv::Mat* image : {&noise, &shapes}) {
    auto det = Detector().Detect(*image);
    ASSERT_TRUE(det.ok());
    EXPECT_TRUE(det->empty());
  }
}

TEST(AprilTagDetectorTest, GreyAndBgrGiveTheSameResult) {
  Scene s = MakeScene("tagStandard52h13", 99, 70, 1.1, 0.1, {120, 110}, cv::Size(240, 220));
  cv::Mat bgr;
  cv::cvtColor(s.image, bgr, cv::COLOR_GRAY2BGR);
  auto grey_det = Detector().Detect(s.image);
  auto bgr_det = Detector().Detect(bgr);
  ASSERT_TRUE(grey_det.ok() && bgr_det.ok());
  ASSERT_EQ(grey_det->size(), 1u);
  ASSERT_EQ(bgr_det->size(), 1u);
  EXPECT_EQ(grey_det->front().id, bgr_det->front().id);
  for (size_t k = 0; k < 4; ++k) EXPECT_EQ(grey_det->front().corners[k], bgr_det->front().corners[k]);
  EXPECT_EQ(grey_det->front().homography, bgr_det->front().homography);
}

TEST(AprilTagDetectorTest, RejectsUnsupportedImages) {
  EXPECT_EQ(Detector().Detect(cv::Mat()).error().code, ErrorCode::kInvalidArgument);
  auto f = Detector().Detect(cv::Mat(10, 10, CV_32FC1, cv::Scalar(0)));
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("CV_8UC1"), std::string::npos) << f.error().message;
  EXPECT_FALSE(Detector().Detect(cv::Mat(10, 10, CV_8UC4, cv::Scalar(0))).ok());
}

TEST(AprilTagDetectorTest, OptionsCheck) {
  AprilTagDetectorOptions o;
  EXPECT_TRUE(o.Check().ok());
  EXPECT_EQ(o.families, std::vector<std::string>{"tagStandard52h13"});
  EXPECT_EQ(o.error_bits, kFamilyErrorBits);  // per family: tagStandard52h13 gets 1
  auto bad = [](auto mutate) {
    AprilTagDetectorOptions x;
    mutate(x);
    return x.Check();
  };
  Status s = bad([](auto& x) { x.families = {"tag99h99"}; });
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("tag99h99"), std::string::npos);
  EXPECT_NE(s.error().message.find("tagStandard52h13"), std::string::npos);  // lists known families
  EXPECT_FALSE(bad([](auto& x) { x.families = {}; }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.families = {"tag36h11", "tag36h11"}; }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.error_bits = -2; }).ok());
  EXPECT_TRUE(bad([](auto& x) { x.error_bits = kFamilyErrorBits; }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.min_white_black_diff_floor = 21; }).ok());  // above the ceiling
  EXPECT_FALSE(bad([](auto& x) { x.response = CameraResponse::Gamma(0.0); }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.error_bits = 4; }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.families = {"tag16h5"}; x.error_bits = 3; }).ok());  // h = 5
  EXPECT_FALSE(bad([](auto& x) { x.quad_decimate = 0.5; }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.quad_decimate = std::nan(""); }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.nthreads = 0; }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.decode_sharpening = -1; }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.min_decision_margin = -1; }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.min_white_black_diff = -1; }).ok());
  EXPECT_FALSE(bad([](auto& x) { x.min_white_black_diff = 256; }).ok());
  EXPECT_FALSE(AprilTagDetector::Create(AprilTagDetectorOptions{{"nope"}}).ok());
}

TEST(AprilTagDetectorTest, MovedDetectorStillDetects) {
  AprilTagDetectorOptions options;
  options.families = {"tag36h11"};
  options.error_bits = 0;
  auto created = AprilTagDetector::Create(options);
  ASSERT_TRUE(created.ok());
  AprilTagDetector moved = std::move(created).value();
  Scene s = MakeScene("tag36h11", 3, 80, 0.2, 0.0, {100, 100}, cv::Size(200, 200), 255);
  auto det = moved.Detect(s.image);
  ASSERT_TRUE(det.ok());
  ASSERT_EQ(det->size(), 1u);
  EXPECT_EQ(det->front().id, 3);
  EXPECT_EQ(moved.options().error_bits, 0);
}

TEST(AprilTagDetectorTest, MinDecisionMarginFilters) {
  AprilTagDetectorOptions options;
  options.families = {"tag36h11"};
  options.error_bits = 0;
  options.min_decision_margin = 1e6;
  auto d = AprilTagDetector::Create(options);
  ASSERT_TRUE(d.ok());
  Scene s = MakeScene("tag36h11", 3, 80, 0.2, 0.0, {100, 100}, cv::Size(200, 200), 255);
  auto det = d->Detect(s.image);
  ASSERT_TRUE(det.ok());
  EXPECT_TRUE(det->empty());
}

// Sensor noise of sigma `sigma` grey levels, fixed seed.
void AddNoise(cv::Mat& image, double sigma, int seed) {
  cv::Mat noise(image.size(), CV_16SC1);
  cv::RNG rng(static_cast<uint64_t>(seed));
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::Mat wide;
  image.convertTo(wide, CV_16SC1);
  wide += noise;
  wide.convertTo(image, CV_8UC1);  // saturates
}

// A tag of only 40 grey levels of contrast (black 100, white 140) under noise of
// sigma 2 is still found with the default min_white_black_diff.
TEST(AprilTagDetectorTest, LowContrastTagUnderNoiseIsFound) {
  Scene s = MakeScene("tagStandard52h13", 4711, 60, 0.3, 0.1, {150.3, 140.6}, cv::Size(300, 300));
  s.image.convertTo(s.image, CV_8UC1, 40.0 / 255.0, 100.0);
  AddNoise(s.image, 2.0, 5);
  auto det = Detector().Detect(s.image);
  ASSERT_TRUE(det.ok());
  ASSERT_EQ(det->size(), 1u);
  EXPECT_EQ(det->front().id, 4711);
  EXPECT_LT(MaxCornerError(det->front(), s), 0.3);
}

// A quad of 11 px: the quad search at decimation 2 sees it 5.5 px across and
// misses it; a per-call decimation of 1 finds it, and the override does not
// stick to later calls.
TEST(AprilTagDetectorTest, PerCallDecimationFindsSmallTags) {
  Scene s = MakeScene("tagStandard52h13", 321, 11.0, 0.2, 0.0, {60.2, 50.7}, cv::Size(120, 100), 160);
  ASSERT_EQ(Detector().options().quad_decimate, 2.0);
  auto coarse = Detector().Detect(s.image);
  ASSERT_TRUE(coarse.ok());
  EXPECT_TRUE(coarse->empty());
  auto fine = Detector().Detect(s.image, DetectRequest{.quad_decimate = 1.0, .regions = {}});
  ASSERT_TRUE(fine.ok());
  ASSERT_EQ(fine->size(), 1u);
  EXPECT_EQ(fine->front().id, 321);
  EXPECT_LT(MaxCornerError(fine->front(), s), 1.0);
  auto again = Detector().Detect(s.image);
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->empty());
  EXPECT_EQ(Detector().options().quad_decimate, 2.0);
}

// Two tags in a noisy frame; regions select which are searched.
class RegionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    left_ = MakeScene("tagStandard52h13", 1200, 60, 0.4, 0.1, {160.3, 240.8}, cv::Size(640, 480));
    right_ = MakeScene("tagStandard52h13", 3400, 80, -0.9, 0.0, {470.6, 230.2}, cv::Size(640, 480));
    image_ = left_.image.clone();
    right_.image(cv::Rect(320, 0, 320, 480)).copyTo(image_(cv::Rect(320, 0, 320, 480)));
    AddNoise(image_, 2.0, 9);
    auto full = Detector().Detect(image_);
    ASSERT_TRUE(full.ok());
    ASSERT_EQ(full->size(), 2u);
    full_ = *full;
  }
  const TagDetection& FullOf(int id) const { return full_[0].id == id ? full_[0] : full_[1]; }
  static double MaxCornerDifference(const TagDetection& a, const TagDetection& b) {
    double e = (a.centre - b.centre).norm();
    for (size_t k = 0; k < 4; ++k) e = std::max(e, (a.corners[k] - b.corners[k]).norm());
    return e;
  }
  Scene left_, right_;
  cv::Mat image_;
  std::vector<TagDetection> full_;
};

TEST_F(RegionsTest, TagInsideIsFoundWithFullFrameCornersTagOutsideIsNot) {
  // The left tag's printed square spans 100 px (10 of its 6-cell quad's 60 px);
  // an odd origin, so the region's pixel grid differs from the frame's tiles.
  for (double decimate : {0.0, 1.0}) {
    auto det =
        Detector().Detect(image_, DetectRequest{.quad_decimate = decimate, .regions = {{87, 163, 151, 157}}});
    ASSERT_TRUE(det.ok()) << det.error().ToString();
    ASSERT_EQ(det->size(), 1u) << "decimate " << decimate;
    EXPECT_EQ(det->front().id, 1200);
    if (decimate == 0.0) {
      // libapriltag's corners differ in the last bits (its arithmetic runs in the
      // region's coordinates); the sub-pixel fit on the whole image then agrees.
      EXPECT_LT(MaxCornerDifference(det->front(), FullOf(1200)), 1e-4);
    }
    EXPECT_LT(MaxCornerError(det->front(), left_), 0.1);
  }
  // Around nothing.
  auto none = Detector().Detect(image_, DetectRequest{.quad_decimate = 0.0, .regions = {{250, 20, 100, 100}}});
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

// Small blurred tags (quads of 19..23 px): libapriltag's quad fit in a region
// can differ slightly from the full frame's (its clusters depend on the
// region's pixel layout), so the refined corners agree to 0.05 px here (the
// worst measured 0.042 px), not to rounding as for the larger tags above.
TEST(AprilTagDetectorRegionsTest, SmallBlurredTagsKeepTheirFullFrameCorners) {
  cv::Mat image(400, 640, CV_8UC1, cv::Scalar(150));
  std::vector<Scene> tags;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector2d centre(50.0 + 75.0 * i + 0.13 * i, 120.0 + 150.0 * (i % 2) + 0.29 * i);
    tags.push_back(MakeScene("tagStandard52h13", 500 + 37 * i, 19.0 + 0.6 * i, 0.3 * i, 0.05 * (i % 3), centre,
                             image.size(), 150));
    const cv::Rect box(static_cast<int>(centre.x()) - 20, static_cast<int>(centre.y()) - 20, 40, 40);
    tags.back().image(box).copyTo(image(box));
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 0.8);
  AddNoise(image, 2.0, 13);
  auto full = Detector().Detect(image);
  ASSERT_TRUE(full.ok());
  ASSERT_GE(full->size(), 4u);  // not all: some are at the detector's limit (5 of 8 found)
  for (const TagDetection& f : *full) {
    // The printed square with two tiles (16 px at decimation 2) to spare, at an
    // odd origin off the tile grid.
    const int half = static_cast<int>((10.0 / 6.0) * (f.corners[1] - f.corners[0]).norm() / 2.0) + 16 + 3;
    const cv::Rect region(static_cast<int>(f.centre.x()) - half + 3, static_cast<int>(f.centre.y()) - half + 1,
                          2 * half, 2 * half);
    auto det = Detector().Detect(image, DetectRequest{.quad_decimate = 0.0, .regions = {region}});
    ASSERT_TRUE(det.ok());
    ASSERT_EQ(det->size(), 1u) << "tag " << f.id;
    EXPECT_EQ(det->front().id, f.id);
    double diff = (det->front().centre - f.centre).norm();
    for (size_t k = 0; k < 4; ++k) diff = std::max(diff, (det->front().corners[k] - f.corners[k]).norm());
    EXPECT_LT(diff, 0.05) << "tag " << f.id;
  }
}

TEST_F(RegionsTest, OverlappingAndClippedRegions) {
  // Two regions that both hold the left tag, one partly outside the image
  // (clipped), and one holding the right tag that runs past the image's edge.
  const DetectRequest request{.regions = {{60, 150, 200, 180}, {-40, 120, 300, 250}, {380, 110, 400, 250}}};
  auto det = Detector().Detect(image_, request);
  ASSERT_TRUE(det.ok()) << det.error().ToString();
  ASSERT_EQ(det->size(), 2u);
  EXPECT_EQ((*det)[0].id, 1200);
  EXPECT_EQ((*det)[1].id, 3400);
  EXPECT_LT(MaxCornerDifference((*det)[0], FullOf(1200)), 1e-4);
  EXPECT_LT(MaxCornerDifference((*det)[1], FullOf(3400)), 1e-4);
  // Wholly outside, or too small for any tag: nothing, no error.
  auto outside =
      Detector().Detect(image_, DetectRequest{.quad_decimate = 0.0, .regions = {{700, 10, 50, 50}, {150, 230, 6, 6}}});
  ASSERT_TRUE(outside.ok());
  EXPECT_TRUE(outside->empty());
}

TEST_F(RegionsTest, BadRequestsAreRefused) {
  auto negative = Detector().Detect(image_, DetectRequest{.quad_decimate = 0.0, .regions = {{10, 10, -5, 20}}});
  ASSERT_FALSE(negative.ok());
  EXPECT_EQ(negative.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(negative.error().message.find("regions[0]"), std::string::npos) << negative.error().message;
  for (double bad : {0.5, -1.0, std::nan("")}) {
    auto r = Detector().Detect(image_, DetectRequest{.quad_decimate = bad, .regions = {}});
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().message.find("quad_decimate"), std::string::npos);
  }
}

// Frames of the independent renderer (testing/independent_tag_render.h): one
// tag36h11 tag each (a small decode table: cheap detectors), quads 50..110 px,
// tilted up to 35 degrees, supersampled 8 x 8.
struct IndependentFrames {
  std::vector<independent::Rendered> frames;
  std::vector<int> ids;
};

IndependentFrames RenderIndependent(independent::Imaging imaging, const independent::Lighting& lighting,
                                    int count, std::uint64_t seed) {
  apriltag_family_t* family = tag36h11_create();
  IndependentFrames out;
  std::mt19937_64 rng(seed);
  independent::Pinhole cam;
  cam.width = cam.height = 320;
  cam.cx = cam.cy = 159.5;
  imaging.supersampling = 8;
  for (int i = 0; i < count; ++i) {
    const int id = static_cast<int>(rng() % 587);
    const independent::TagPose pose = independent::DrawPose(rng, cam, 8, 50.0 + 60.0 * (i % 5) / 4.0, 0.6);
    out.frames.push_back(independent::RenderTag(family, id, pose, cam, lighting, imaging, rng()));
    out.ids.push_back(id);
  }
  tag36h11_destroy(family);
  return out;
}

AprilTagDetector Tag36h11Detector(const CameraResponse& response, bool adaptive) {
  AprilTagDetectorOptions options;
  options.families = {"tag36h11"};
  options.error_bits = 0;
  options.response = response;
  options.adaptive_threshold = adaptive;
  return AprilTagDetector::Create(options).value();
}

// Median over the frames of the worst corner error; -1 if a tag is missed.
double MedianWorstCorner(const AprilTagDetector& detector, const IndependentFrames& f) {
  std::vector<double> worst;
  for (size_t i = 0; i < f.frames.size(); ++i) {
    auto det = detector.Detect(f.frames[i].image);
    if (!det.ok() || det->size() != 1 || det->front().id != f.ids[i]) return -1.0;
    double w = 0.0;
    for (size_t k = 0; k < 4; ++k) w = std::max(w, (det->front().corners[k] - f.frames[i].corners[k]).norm());
    worst.push_back(w);
  }
  std::nth_element(worst.begin(), worst.begin() + static_cast<std::ptrdiff_t>(worst.size() / 2), worst.end());
  return worst[worst.size() / 2];
}

// Gamma-encoded frames with 1 px of blur: an edge fit on the encoded grey
// levels puts the corners outward; linearised with the camera's response it
// does not (the issue measured 0.7 px and 0.03 px).
TEST(AprilTagDetectorTest, LinearisingWithTheResponseRemovesTheGammaBiasOfBlurredCorners) {
  independent::Imaging imaging;
  imaging.response = independent::Response::kGamma22;
  imaging.blur_sigma_px = 1.0;
  const IndependentFrames frames = RenderIndependent(imaging, {}, 5, 21);
  const AprilTagDetector linearised = Tag36h11Detector(CameraResponse::Gamma(2.2), true);
  const AprilTagDetector encoded = Tag36h11Detector(CameraResponse::Linear(), true);
  const double good = MedianWorstCorner(linearised, frames);
  const double biased = MedianWorstCorner(encoded, frames);
  EXPECT_GE(good, 0.0);
  EXPECT_LT(good, 0.1);
  EXPECT_GT(biased, 0.4);  // the bias the linearisation removes
}

// 10 grey levels of contrast on a clean frame: a fixed threshold of 20 loses the
// tag, the adaptive one (down to libapriltag's 5 on a clean frame) finds it.
TEST(AprilTagDetectorTest, AdaptiveThresholdFindsLowContrastTags) {
  independent::Imaging imaging;
  imaging.response = independent::Response::kGamma22;
  imaging.blur_sigma_px = 1.0;
  imaging.read_noise = 0.001;
  imaging.shot_noise = 0.002;
  independent::Lighting dim;
  dim.background = independent::DecodeResponse(independent::Response::kGamma22, 128.0 / 255.0);
  dim.paper = independent::DecodeResponse(independent::Response::kGamma22, 133.0 / 255.0);
  dim.ink = independent::DecodeResponse(independent::Response::kGamma22, 123.0 / 255.0);
  const IndependentFrames frames = RenderIndependent(imaging, dim, 3, 33);
  const AprilTagDetector adaptive = Tag36h11Detector(CameraResponse::Gamma(2.2), true);
  const AprilTagDetector fixed = Tag36h11Detector(CameraResponse::Gamma(2.2), false);
  EXPECT_GE(MedianWorstCorner(adaptive, frames), 0.0) << "a low-contrast tag was missed";
  EXPECT_LT(MedianWorstCorner(adaptive, frames), 0.3);
  for (const independent::Rendered& f : frames.frames) EXPECT_TRUE(fixed.Detect(f.image)->empty());
}

TEST(AprilTagDetectorTest, AdaptiveThresholdFollowsTheNoise) {
  cv::Mat flat(540, 960, CV_8UC1, cv::Scalar(120));
  EXPECT_EQ(AdaptiveWhiteBlackDiff(flat, 2.0, 5, 20), 5);  // no noise: the floor
  cv::Mat noisy = flat.clone();
  AddNoise(noisy, 2.0, 9);
  // 144 samples of sigma 2 span about 5 sigma = 10 levels: 1.5 x that is 15.
  const int t = AdaptiveWhiteBlackDiff(noisy, 2.0, 5, 20);
  EXPECT_GE(t, 13);
  EXPECT_LE(t, 17);
  cv::Mat very_noisy = flat.clone();
  AddNoise(very_noisy, 8.0, 9);
  EXPECT_EQ(AdaptiveWhiteBlackDiff(very_noisy, 2.0, 5, 20), 20);  // the ceiling
  EXPECT_EQ(AdaptiveWhiteBlackDiff(cv::Mat(20, 20, CV_8UC1, cv::Scalar(0)), 2.0, 5, 20), 20);  // too small
}

TEST(AprilTagDetectorTest, ErrorBitsPerFamilyFitTheMemoryBudget) {
  EXPECT_EQ(DefaultErrorBits(GetTagFamilyLayout("tagStandard52h13").value()), 1);
  EXPECT_EQ(DefaultErrorBits(GetTagFamilyLayout("tag36h11").value()), 2);
  EXPECT_EQ(DefaultErrorBits(GetTagFamilyLayout("tagStandard41h12").value()), 2);
  EXPECT_EQ(DefaultErrorBits(GetTagFamilyLayout("tagCircle49h12").value()), 1);
  EXPECT_EQ(DefaultErrorBits(GetTagFamilyLayout("tag16h5").value()), 2);  // h = 5 allows 2
  for (const std::string& name : TagFamilyNames()) {
    const TagFamilyLayout layout = GetTagFamilyLayout(name).value();
    const int bits = DefaultErrorBits(layout);
    EXPECT_LE(DecodeTableEntries(layout, bits) * kDecodeTableEntryBytes, kDecodeTableBudgetBytes) << name;
    EXPECT_LT(2 * bits, layout.min_hamming) << name;
  }
}

}  // namespace
}  // namespace plantshadow
