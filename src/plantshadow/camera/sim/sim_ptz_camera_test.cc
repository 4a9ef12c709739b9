#include "plantshadow/camera/sim/sim_ptz_camera.h"

#include <cmath>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "plantshadow/camera/sim/sim_intrinsics.h"
#include "plantshadow/testing/sim_test_plant.h"
#include "plantshadow/core/units.h"
#include "plantshadow/geometry/axis_correction.h"
#include "plantshadow/vision/apriltag_detector.h"

namespace plantshadow {
namespace {

using sim_test::AimAt;
using sim_test::TestPlant;

std::unique_ptr<SimPtzCamera> MakeCamera(const Plant& plant) {
  Result<std::unique_ptr<SimPtzCamera>> camera = SimPtzCamera::Create(plant);
  PS_CHECK(camera.ok(), camera.ok() ? "" : camera.error().ToString());
  return std::move(camera).value();
}

TEST(SimPtzCameraTest, VirtualClockFollowsTheMove) {
  const Plant plant = TestPlant();
  auto camera = MakeCamera(plant);
  PtzCamera& ptz = *camera;
  EXPECT_TRUE(ptz.clock().IsVirtual());
  ASSERT_TRUE(ptz.MoveAbsolute({DegToRad(90.0), 0.0, 1.0}, 1.0).ok());
  EXPECT_NEAR(ptz.clock().Now(), 0.05, 1e-12);  // command latency
  ASSERT_TRUE(ptz.WaitUntilIdle(10.0).ok());
  // 90 deg at 150 deg/s, 300 deg/s^2: 0.6 s + 0.5 s of ramps; + settle 0.15 + latency 0.05.
  EXPECT_NEAR(ptz.clock().Now(), 1.3, 1e-12);
  const Result<Frame> frame = ptz.GrabFrame();
  ASSERT_TRUE(frame.ok());
  // First exposure at or after 1.3 s on the 25 Hz grid is 1.32 s; delivered 0.12 s later.
  EXPECT_NEAR(frame->timestamp, 1.44, 1e-9);
  EXPECT_NEAR(ptz.clock().Now(), 1.44, 1e-9);
  EXPECT_NEAR(frame->position.pan, DegToRad(90.0), 1e-12);
  // The next grab is the next frame of the stream.
  const Result<Frame> next = ptz.GrabFrame();
  ASSERT_TRUE(next.ok());
  EXPECT_NEAR(next->timestamp, 1.48, 1e-9);
}

TEST(SimPtzCameraTest, TimeoutAndBadCommands) {
  auto camera = MakeCamera(TestPlant());
  ASSERT_TRUE(camera->MoveAbsolute({DegToRad(180.0), DegToRad(-90.0), 9999.0}, 0.01).ok());
  const Status wait = camera->WaitUntilIdle(1.0);
  ASSERT_FALSE(wait.ok());
  EXPECT_EQ(wait.error().code, ErrorCode::kTimeout);
  EXPECT_NEAR(camera->clock().Now(), 1.05, 1e-12);
  EXPECT_EQ(camera->MoveAbsolute({0.0, DegToRad(10.0), 1.0}, 0.5).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(camera->MoveAbsolute({0.0, -0.1, 1.0}, 0.0).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(camera->MoveAbsolute({std::nan(""), -0.1, 1.0}, 0.5).error().code, ErrorCode::kInvalidArgument);
  const Result<PtzLimits> limits = camera->GetLimits();
  ASSERT_TRUE(limits.ok());
  EXPECT_TRUE(limits->endless_pan);
  EXPECT_NEAR(RadToDeg(limits->min_tilt), -90.0, 1e-12);
  EXPECT_EQ(limits->max_zoom, 9999.0);
  EXPECT_NE(camera->Describe().find("virtual"), std::string::npos);
}

TEST(SimPtzCameraTest, GrabAimedAtATagSeesItAtTheTrueCornersAndSameSeedSameFrames) {
  const Plant plant = TestPlant();
  auto a = MakeCamera(plant);
  auto b = MakeCamera(plant);
  const PanTilt aim = AimAt(plant, {13.0, 7.5, 0.0});  // landmark L0, tag 0
  Result<AprilTagDetector> detector = AprilTagDetector::Create();
  ASSERT_TRUE(detector.ok());
  Frame frames[2];
  int i = 0;
  for (SimPtzCamera* cam : {a.get(), b.get()}) {
    ASSERT_TRUE(cam->MoveAbsolute({aim.pan, aim.tilt, 5000.0}, 1.0).ok());
    ASSERT_TRUE(cam->WaitUntilIdle(10.0).ok());
    Result<Frame> f = cam->GrabFrame();
    ASSERT_TRUE(f.ok());
    frames[i++] = *f;
  }
  EXPECT_EQ(frames[0].timestamp, frames[1].timestamp);
  EXPECT_EQ(cv::norm(frames[0].image, frames[1].image, cv::NORM_L1), 0.0);
  const Result<std::vector<TagTruth>> truth = a->TruthOf(frames[0]);
  ASSERT_TRUE(truth.ok());
  const Result<std::vector<TagDetection>> detections = detector->Detect(frames[0].image);
  ASSERT_TRUE(detections.ok());
  ASSERT_EQ(detections->size(), 1u);
  const TagDetection& d = detections->front();
  EXPECT_EQ(d.id, 0);
  const TagTruth* t = nullptr;
  for (const TagTruth& x : *truth)
    if (x.tag_id == 0) t = &x;
  ASSERT_NE(t, nullptr);
  EXPECT_GT(t->min_edge_px, 50.0);
  // Within the readout quantisation (0.005 deg) the tag is at the image centre.
  EXPECT_LT((t->centre - Eigen::Vector2d(959.5, 539.5)).norm(), 1.0);
  for (int k = 0; k < 4; ++k) EXPECT_LT((d.corners[k] - t->corners[k]).norm(), 0.3);
  EXPECT_EQ(a->TruthOf(Frame{}).error().code, ErrorCode::kNotFound);
}

TEST(SimPtzCameraTest, SystematicErrorsMatchTheAxisCorrectionModel) {
  Plant plant = TestPlant();
  MechanicsModel& m = plant.simulation->mechanics;
  m.tilt_error_slope = 0.0132;
  m.tilt_error_offset_deg = 1.241;
  m.tilt_axis_offset_deg = 0.06;
  m.pan_offset_deg = 0.3;
  auto camera = MakeCamera(plant);
  AxisCorrection correction;
  correction.tilt_slope = m.tilt_error_slope;
  correction.tilt_bias = DegToRad(m.tilt_error_offset_deg);
  correction.pan_offset = DegToRad(m.pan_offset_deg);
  correction.tilt_axis_offset = DegToRad(m.tilt_axis_offset_deg);
  for (const auto& [pan_deg, tilt_deg] : {std::pair{20.0, -30.0}, {-100.0, -75.0}, {170.0, -5.0}}) {
    ASSERT_TRUE(camera->MoveAbsolute({DegToRad(pan_deg), DegToRad(tilt_deg), 1.0}, 1.0).ok());
    const PtzPosition reported = *camera->GetPosition();
    const PanTilt expected = correction.TrueFromReported({reported.pan, reported.tilt});
    const Eigen::Vector3d axis = camera->mechanics().TrueCameraFromView().col(2);
    EXPECT_LT((axis - BearingFromPanTilt(expected)).norm(), 1e-9) << pan_deg << " " << tilt_deg;
  }
}

TEST(SimPtzCameraTest, AutofocusDelaysRestOnlyAfterAZoomChange) {
  Plant plant = TestPlant();
  plant.simulation->imaging.autofocus_time_s = 0.8;
  auto camera = MakeCamera(plant);
  ASSERT_TRUE(camera->MoveAbsolute({DegToRad(90.0), 0.0, 1.0}, 1.0).ok());  // zoom unchanged
  ASSERT_TRUE(camera->WaitUntilIdle(10.0).ok());
  EXPECT_NEAR(camera->clock().Now(), 1.3, 1e-12);  // as without autofocus (VirtualClockFollowsTheMove)
  ASSERT_TRUE(camera->MoveAbsolute({DegToRad(90.0), 0.0, 1001.0}, 1.0).ok());
  ASSERT_TRUE(camera->WaitUntilIdle(10.0).ok());
  // Latency 0.05 + zoom travel 2.5 s x 1000 / 9998 + settle 0.15 + autofocus 0.8.
  EXPECT_NEAR(camera->clock().Now(), 1.3 + 0.05 + 2.5 * 1000.0 / 9998.0 + 0.15 + 0.8, 1e-9);
}

TEST(SimPtzCameraTest, AFrameExposedDuringASlowMoveIsSmearedAtItsMidExposurePose) {
  Plant plant = TestPlant();
  plant.simulation->mechanics.settle_time_s = 0.0;
  plant.simulation->mechanics.rest_report_lead_s = 0.5;  // reports rest half a second early
  const double shutter = 0.1;
  plant.simulation->imaging.exposure_time_s = shutter;
  plant.simulation->imaging.noise_sigma = 0.0;  // the gradient energy below is the tag's alone
  const PanTilt aim = AimAt(plant, {13.0, 7.5, 0.0});  // tag 0
  const double zoom = 5000.0;
  auto camera = MakeCamera(plant);
  // Start 1 deg of pan short, then approach slowly (1 % speed: 1.8 deg/s).
  ASSERT_TRUE(camera->MoveAbsolute({aim.pan - DegToRad(1.0), aim.tilt, zoom}, 1.0).ok());
  ASSERT_TRUE(camera->WaitUntilIdle(10.0).ok());
  camera->clock().SleepFor(1.0);  // the lead of the first move is over
  ASSERT_TRUE(camera->MoveAbsolute({aim.pan, aim.tilt, zoom}, 0.01).ok());
  ASSERT_TRUE(camera->WaitUntilIdle(10.0).ok());
  const Result<Frame> frame = camera->GrabFrame();
  ASSERT_TRUE(frame.ok());
  const Result<std::vector<TagTruth>> truth = camera->TruthOf(*frame);
  ASSERT_TRUE(truth.ok());
  const TagTruth* t = nullptr;
  for (const TagTruth& x : *truth)
    if (x.tag_id == 0) t = &x;
  ASSERT_NE(t, nullptr);
  // At rest the tag would be at the image centre (up to the readout step); mid-exposure
  // the head is still (motion end - mid exposure) x 1.8 deg/s of pan short of it,
  // which turns the optical axis by that times cos(tilt).
  const double exposure_start = frame->timestamp - plant.simulation->mechanics.stream_latency_s;
  const double mid = exposure_start + 0.5 * shutter;
  const double motion_end = camera->rest_time() + 0.5;
  const double fx = SimIntrinsicsAtZoom(plant.simulation->imaging, zoom).fx;
  const double short_px = fx * DegToRad(1.8 * (motion_end - mid)) * std::cos(aim.tilt);
  EXPECT_GT(short_px, 40.0);
  EXPECT_NEAR((t->centre - Eigen::Vector2d(959.5, 539.5)).norm(), short_px, 0.02 * short_px + 2.0);
  // The smear is symmetric about the mid-exposure pose: the detected centre is the truth's.
  Result<AprilTagDetector> detector = AprilTagDetector::Create();
  ASSERT_TRUE(detector.ok());
  const Result<std::vector<TagDetection>> detections = detector->Detect(frame->image);
  ASSERT_TRUE(detections.ok());
  ASSERT_EQ(detections->size(), 1u);
  EXPECT_LT((detections->front().centre - t->centre).norm(), 0.5);
  // The frame is smeared by about fx cos(tilt) x 1.8 deg/s x 0.1 s along the image
  // motion: edges across it widen, so the gradient energy around the tag drops
  // against a frame at rest (the tag then at the image centre).
  const double smear_px = fx * DegToRad(1.8) * shutter * std::cos(aim.tilt);
  EXPECT_GT(smear_px, 10.0);
  camera->clock().SleepFor(1.0);
  const Result<Frame> later = camera->GrabFrame();
  ASSERT_TRUE(later.ok());
  auto energy_around = [](const cv::Mat& image, const Eigen::Vector2d& c) {
    const cv::Rect around(static_cast<int>(c.x()) - 160, static_cast<int>(c.y()) - 160, 320, 320);
    cv::Mat gx, gy;
    cv::Sobel(image(around), gx, CV_32F, 1, 0);
    cv::Sobel(image(around), gy, CV_32F, 0, 1);
    return cv::norm(gx, cv::NORM_L2SQR) + cv::norm(gy, cv::NORM_L2SQR);
  };
  EXPECT_LT(energy_around(frame->image, t->centre), 0.6 * energy_around(later->image, {959.5, 539.5}));
}

TEST(SimPtzCameraTest, CreateRejectsBadModels) {
  Plant plant = TestPlant();
  plant.simulation->mechanics.max_speed_deg_s = -1.0;
  const auto bad = SimPtzCamera::Create(plant);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("max_speed_deg_s"), std::string::npos);
  plant = TestPlant();
  plant.simulation->imaging.noise_sigma = -1.0;
  EXPECT_FALSE(SimPtzCamera::Create(plant).ok());
  plant = TestPlant();
  plant.simulation->mechanics.rest_report_lead_s = -0.1;
  const auto bad_lead = SimPtzCamera::Create(plant);
  ASSERT_FALSE(bad_lead.ok());
  EXPECT_NE(bad_lead.error().message.find("rest_report_lead_s"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow
