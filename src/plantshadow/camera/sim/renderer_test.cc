#include "plantshadow/camera/sim/renderer.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "plantshadow/camera/sim/scene.h"
#include "plantshadow/camera/sim/sim_intrinsics.h"
#include "plantshadow/testing/sim_test_plant.h"
#include "plantshadow/core/units.h"
#include "plantshadow/vision/apriltag_detector.h"
#include "plantshadow/vision/camera_response.h"

namespace plantshadow {
namespace {

using sim_test::AimAt;
using sim_test::TestPlant;

const AprilTagDetector& Detector() {
  static const AprilTagDetector detector = [] {
    Result<AprilTagDetector> d = AprilTagDetector::Create();
    PS_CHECK(d.ok(), "detector");
    return std::move(d).value();
  }();
  return detector;
}

RenderView ViewAt(const Plant& plant, const PanTilt& pt, double zoom, std::uint64_t frame = 0) {
  RenderView view;
  view.plant_from_camera = plant.simulation->plant_from_camera;
  view.camera_from_view = CameraFromViewRotation(pt);
  view.intrinsics = SimIntrinsicsAtZoom(plant.simulation->imaging, zoom);
  view.frame_index = frame;
  return view;
}

SceneRenderer MakeRenderer(const Plant& plant, RendererOptions options = {}) {
  Result<Scene> scene = BuildScene(plant);
  PS_CHECK(scene.ok(), "scene");
  return SceneRenderer(std::move(scene).value(), plant.simulation->imaging, plant.simulation->seed, options);
}

const SceneTag& TagById(const SceneRenderer& r, int id) {
  for (const SceneTag& t : r.scene().tags)
    if (t.tag_id == id) return t;
  PS_CHECK(false, "no such tag");
  return r.scene().tags.front();
}

// A point on the tag plane seen at pixel p (ray from the camera centre).
Eigen::Vector3d OnTagPlane(const RenderView& v, const SceneTag& tag, const Eigen::Vector2d& p) {
  const Eigen::Matrix3d plant_from_view = v.plant_from_camera.RotationMatrix() * v.camera_from_view;
  const Eigen::Vector3d d = plant_from_view * ViewRayFromPixel(v.intrinsics, p);
  const Eigen::Vector3d& c = v.plant_from_camera.translation;
  const Eigen::Vector3d n = tag.plant_from_tag.RotationMatrix().col(2);
  const double s = n.dot(tag.plant_from_tag.translation - c) / n.dot(d);
  return c + s * d;
}

TEST(RendererTest, TagsAreDetectedWhereTheTruthPutsThem) {
  const Plant plant = TestPlant();
  const SceneRenderer renderer = MakeRenderer(plant);
  int checked_corners = 0;
  int detected = 0;
  for (const int aimed : {0, 1, 2, 10, 11}) {
    for (const double zoom : {1.0, 3000.0, 6000.0}) {
      const SceneTag& tag = TagById(renderer, aimed);
      const RenderView view = ViewAt(plant, AimAt(plant, tag.plant_from_tag.translation), zoom);
      const cv::Mat image = renderer.Render(view);
      ASSERT_EQ(image.type(), CV_8UC1);
      ASSERT_EQ(image.cols, 1920);
      ASSERT_EQ(image.rows, 1080);
      const Result<std::vector<TagDetection>> detections = Detector().Detect(image);
      ASSERT_TRUE(detections.ok());
      std::map<int, const TagDetection*> by_id;
      for (const TagDetection& d : *detections) by_id[d.id] = &d;
      bool saw_aimed = false;
      for (const TagTruth& t : renderer.Truth(view)) {
        if (!t.fully_visible || t.min_edge_px < 14.0) continue;
        SCOPED_TRACE("aimed at " + std::to_string(aimed) + ", zoom " + std::to_string(zoom) + ", tag " +
                     std::to_string(t.tag_id) + ", edge " + std::to_string(t.min_edge_px) + " px");
        saw_aimed = saw_aimed || t.tag_id == aimed;
        ASSERT_TRUE(by_id.count(t.tag_id)) << "a fully visible tag was not detected";
        ++detected;
        const TagDetection& d = *by_id[t.tag_id];
        const double tol = t.min_edge_px >= 50.0 ? 0.3 : 1.0;
        EXPECT_LT((d.centre - t.centre).norm(), tol);
        for (int i = 0; i < 4; ++i) EXPECT_LT((d.corners[i] - t.corners[i]).norm(), tol) << "corner " << i;
        if (t.min_edge_px >= 50.0) ++checked_corners;
      }
      EXPECT_TRUE(saw_aimed);
      // Nothing is detected that the truth does not hold.
      for (const TagDetection& d : *detections) {
        bool known = false;
        for (const TagTruth& t : renderer.Truth(view)) known = known || t.tag_id == d.id;
        EXPECT_TRUE(known) << "phantom tag " << d.id;
      }
    }
  }
  EXPECT_GE(detected, 15);
  EXPECT_GE(checked_corners, 8);  // enough views where the 0.3 px floor applies
}

TEST(RendererTest, YawFromTheDetectedCornersIsTheTrueYaw) {
  const Plant plant = TestPlant();
  const SceneRenderer renderer = MakeRenderer(plant);
  // F1's mark: facility yaw 10 + mounting 30 = 40 deg; landmark L1: -50 deg.
  for (const auto& [id, yaw_deg] : std::map<int, double>{{10, 40.0}, {1, -50.0}, {0, 0.0}}) {
    const SceneTag& tag = TagById(renderer, id);
    const RenderView view = ViewAt(plant, AimAt(plant, tag.plant_from_tag.translation), 5000.0);
    const Result<std::vector<TagDetection>> detections = Detector().Detect(renderer.Render(view));
    ASSERT_TRUE(detections.ok());
    const TagDetection* d = nullptr;
    for (const TagDetection& x : *detections)
      if (x.id == id) d = &x;
    ASSERT_NE(d, nullptr) << id;
    // Corner 0 -> 1 is the tag's +x axis, corner 1 -> 2 its +y axis (vision/apriltag_detector.h).
    const Eigen::Vector3d x_axis = OnTagPlane(view, tag, d->corners[1]) - OnTagPlane(view, tag, d->corners[0]);
    const Eigen::Vector3d y_axis = OnTagPlane(view, tag, d->corners[2]) - OnTagPlane(view, tag, d->corners[1]);
    EXPECT_NEAR(RadToDeg(WrapAngle(std::atan2(x_axis.y(), x_axis.x()) - DegToRad(yaw_deg))), 0.0, 0.3) << id;
    EXPECT_GT(x_axis.cross(y_axis).z(), 0.0) << "the face points up: corners run counter-clockwise about +z";
    EXPECT_NEAR(x_axis.norm(), tag.quad_edge, 0.002);
  }
}

TEST(RendererTest, TagBehindAFacilityIsNotSeen) {
  Plant plant = TestPlant();
  const Eigen::Vector3d hidden(10.0, 12.8, 0.0);
  {
    const SceneRenderer renderer = MakeRenderer(plant);
    const RenderView view = ViewAt(plant, AimAt(plant, hidden), 4000.0);
    for (const TagTruth& t : renderer.Truth(view)) EXPECT_NE(t.tag_id, 3) << "hidden tag in the truth";
    const Result<std::vector<TagDetection>> detections = Detector().Detect(renderer.Render(view));
    ASSERT_TRUE(detections.ok());
    for (const TagDetection& d : *detections) EXPECT_NE(d.id, 3);
  }
  // Without the facility in front the same view sees it.
  plant.facilities.pop_back();
  plant.simulation->plant_from_facility.erase("F2");
  const SceneRenderer renderer = MakeRenderer(plant);
  const RenderView view = ViewAt(plant, AimAt(plant, hidden), 4000.0);
  bool in_truth = false;
  for (const TagTruth& t : renderer.Truth(view)) in_truth = in_truth || (t.tag_id == 3 && t.fully_visible);
  EXPECT_TRUE(in_truth);
  const Result<std::vector<TagDetection>> detections = Detector().Detect(renderer.Render(view));
  ASSERT_TRUE(detections.ok());
  bool seen = false;
  for (const TagDetection& d : *detections) seen = seen || d.id == 3;
  EXPECT_TRUE(seen);
}

TEST(RendererTest, PartlyHiddenAndCutTagsAreFlagged) {
  const Plant plant = TestPlant();
  const SceneRenderer renderer = MakeRenderer(plant);
  // Aim 0.8 image widths beside tag 0 so that it straddles the image border.
  const SceneTag& tag = TagById(renderer, 0);
  RenderView view = ViewAt(plant, AimAt(plant, tag.plant_from_tag.translation), 6000.0);
  const std::vector<TagTruth> centred = renderer.Truth(view);
  const TagTruth* t0 = nullptr;
  for (const TagTruth& t : centred)
    if (t.tag_id == 0) t0 = &t;
  ASSERT_NE(t0, nullptr);
  EXPECT_TRUE(t0->fully_visible);
  EXPECT_NEAR(t0->centre.x(), 959.5, 1e-6);
  EXPECT_NEAR(t0->centre.y(), 539.5, 1e-6);
  view.intrinsics.cx -= 959.5;  // shift the tag onto the left border
  for (const TagTruth& t : renderer.Truth(view)) {
    if (t.tag_id == 0) {
      EXPECT_FALSE(t.in_image);
      EXPECT_FALSE(t.fully_visible);
    }
  }
}

TEST(RendererTest, SameSeedAndFrameGiveTheSameImage) {
  const Plant plant = TestPlant();
  const SceneRenderer a = MakeRenderer(plant);
  const SceneRenderer b = MakeRenderer(plant);
  Plant other = plant;
  other.simulation->seed = 8;
  const SceneRenderer c = MakeRenderer(other);
  const RenderView v0 = ViewAt(plant, {0.3, -1.2}, 1500.0, 5);
  RenderView v1 = v0;
  v1.frame_index = 6;
  const cv::Mat i0 = a.Render(v0);
  EXPECT_EQ(cv::norm(i0, b.Render(v0), cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(i0, a.Render(v1), cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(i0, c.Render(v0), cv::NORM_L1), 0.0);
  // The noise has the configured strength: ideal vs imaged differ by about sigma.
  const SceneRenderer ideal = MakeRenderer(plant, RendererOptions{4, false});
  cv::Mat diff;
  cv::Mat(i0).convertTo(diff, CV_32F);
  cv::Mat ideal_f;
  ideal.Render(v0).convertTo(ideal_f, CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff - ideal_f, mean, stddev);
  EXPECT_GT(stddev[0], 1.0);
  EXPECT_LT(stddev[0], 12.0);
}

// A still image of tag 0 without noise, gain scatter or blur, JPEG near-lossless.
struct CleanView {
  Plant plant = TestPlant();
  RenderView view;
  CleanView() {
    ImagingModel& im = plant.simulation->imaging;
    im.noise_sigma = 0.0;
    im.exposure_variation = 0.0;
    im.defocus_blur_px = 0.0;
    im.jpeg_quality = 100;
    im.response = "linear";
    view = ViewAt(plant, AimAt(plant, {13.0, 7.5, 0.0}), 4000.0);
  }
  cv::Mat Render() const { return MakeRenderer(plant).Render(view); }
};

TEST(RendererTest, ResponseExposureAndContrastActOnLinearLight) {
  CleanView clean;
  const cv::Mat linear = clean.Render();
  const cv::Mat ideal = MakeRenderer(clean.plant, RendererOptions{4, false}).Render(clean.view);
  clean.plant.simulation->imaging.response = "srgb";
  const cv::Mat srgb = clean.Render();
  clean.plant.simulation->imaging.response = "gamma 2.2";
  clean.plant.simulation->imaging.contrast = 0.1;
  const cv::Mat low = clean.Render();
  clean.plant.simulation->imaging.response = "linear";
  clean.plant.simulation->imaging.contrast = 1.0;
  clean.plant.simulation->imaging.exposure = 2.0;
  const cv::Mat over = clean.Render();
  int checked = 0, clipped = 0;
  for (int v = 0; v < ideal.rows; v += 7) {
    for (int u = 0; u < ideal.cols; u += 7) {
      const double l = ideal.at<unsigned char>(v, u);
      // Only where the ideal image is flat (JPEG and the 8-bit ideal are exact there).
      bool flat = true;
      for (int dv = -4; dv <= 4 && flat; ++dv)
        for (int du = -4; du <= 4 && flat; ++du) {
          const int uu = std::clamp(u + du, 0, ideal.cols - 1), vv = std::clamp(v + dv, 0, ideal.rows - 1);
          flat = ideal.at<unsigned char>(vv, uu) == l;
        }
      if (!flat) continue;
      ++checked;
      EXPECT_NEAR(linear.at<unsigned char>(v, u), l, 1.5);
      const double srgb_expected = 255.0 * CameraResponse::Srgb().Encode(l / 255.0);
      EXPECT_NEAR(srgb.at<unsigned char>(v, u), srgb_expected, 1.5) << "linear " << l;
      const double low_expected = 255.0 * CameraResponse::Gamma(2.2).Encode((0.1 * l + 0.9 * 127.5) / 255.0);
      EXPECT_NEAR(low.at<unsigned char>(v, u), low_expected, 1.5) << "linear " << l;
      EXPECT_NEAR(over.at<unsigned char>(v, u), std::min(255.0, 2.0 * l), 1.5);
      clipped += 2.0 * l > 255.0;
    }
  }
  EXPECT_GT(checked, 2000);
  EXPECT_GT(clipped, 20);  // the tag's white cells (218) clip at exposure 2
}

TEST(RendererTest, MotionBlurIsABoxAlongTheMotion) {
  CleanView clean;
  const cv::Mat still = clean.Render();
  RenderView moving = clean.view;
  moving.motion_blur_px = Eigen::Vector2d(8.0, 0.0);
  const cv::Mat smeared = MakeRenderer(clean.plant).Render(moving);
  // The same box applied to the still image: 9 taps, the two ends halved.
  cv::Mat1f kernel(1, 9, 1.0f);
  kernel(0, 0) = kernel(0, 8) = 0.5f;
  kernel /= 8.0f;
  cv::Mat still_f, expected, smeared_f;
  still.convertTo(still_f, CV_32F);
  cv::filter2D(still_f, expected, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  smeared.convertTo(smeared_f, CV_32F);
  // Around tag 0 (JPEG at quality 100 still rounds by about 0.3 levels elsewhere).
  Eigen::Vector2d c(959.5, 539.5);  // tag 0, aimed at
  for (const TagTruth& t : MakeRenderer(clean.plant).Truth(clean.view))
    if (t.tag_id == 0) c = t.centre;
  const cv::Rect around(static_cast<int>(c.x()) - 150, static_cast<int>(c.y()) - 150, 300, 300);
  const double model_error = cv::norm(expected(around), smeared_f(around), cv::NORM_L1) / around.area();
  const double smear = cv::norm(still_f(around), smeared_f(around), cv::NORM_L1) / around.area();
  EXPECT_LT(model_error, 0.6);
  EXPECT_GT(smear, 10.0 * model_error);  // and it does smear
}

// The virtual camera draws the plant file's family, and a detector of that family
// (its default error bits: 2 for tag36h11 and tagStandard41h12) finds the tags at
// their true corners, as the tagStandard52h13 default does (what capture relies on).
TEST(RendererTest, EveryFamilyIsDrawnAndFoundAtItsTrueCorners) {
  for (const std::string family : {"tag36h11", "tagStandard41h12", "tagStandard52h13"}) {
    Plant plant = TestPlant();
    plant.markers.family = family;
    const SceneRenderer renderer = MakeRenderer(plant);
    AprilTagDetectorOptions options;
    options.families = {family};
    options.response = ParseCameraResponse(plant.simulation->imaging.response).value();
    const AprilTagDetector detector = AprilTagDetector::Create(options).value();
    int checked = 0;
    for (const int aimed : {0, 1, 10}) {
      const RenderView view = ViewAt(plant, AimAt(plant, TagById(renderer, aimed).plant_from_tag.translation), 3000.0);
      const std::vector<TagDetection> found = detector.Detect(renderer.Render(view)).value();
      for (const TagTruth& t : renderer.Truth(view)) {
        if (!t.fully_visible || t.min_edge_px < 50.0) continue;
        const TagDetection* d = nullptr;
        for (const TagDetection& x : found)
          if (x.id == t.tag_id) d = &x;
        ASSERT_NE(d, nullptr) << family << " tag " << t.tag_id;
        EXPECT_EQ(d->family, family);
        for (size_t k = 0; k < 4; ++k) EXPECT_LT((d->corners[k] - t.corners[k]).norm(), 0.3) << family;
        ++checked;
      }
    }
    EXPECT_GE(checked, 3) << family;
  }
}

TEST(RendererTest, BadSceneInputIsATypedError) {
  Plant plant = TestPlant();
  plant.simulation->plant_from_facility.erase("F1");
  const Result<Scene> missing = BuildScene(plant);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("'F1'"), std::string::npos);
  plant = TestPlant();
  plant.simulation->plant_from_camera.translation.z() = 9.0;  // above the roof
  EXPECT_FALSE(BuildScene(plant).ok());
  plant = TestPlant();
  plant.simulation.reset();
  EXPECT_EQ(BuildScene(plant).error().code, ErrorCode::kInvalidArgument);
  ImagingModel imaging;
  imaging.jpeg_quality = 0;
  EXPECT_FALSE(CheckImagingModel(imaging).ok());
  imaging = ImagingModel{};
  imaging.response = "gamma";
  const Status bad_response = CheckImagingModel(imaging);
  ASSERT_FALSE(bad_response.ok());
  EXPECT_NE(bad_response.error().message.find("simulation.imaging.response"), std::string::npos);
  imaging = ImagingModel{};
  imaging.contrast = 0.0;
  EXPECT_FALSE(CheckImagingModel(imaging).ok());
  imaging = ImagingModel{};
  imaging.exposure = 0.0;
  EXPECT_FALSE(CheckImagingModel(imaging).ok());
}

}  // namespace
}  // namespace plantshadow
