// `plantshadow calibrate axes|zoom --camera URI (--plant FILE | --scenario NAME)
//  [--camera-pose X,Y,Z,ROLL_DEG,PITCH_DEG,YAW_DEG] [--profile IN.yaml] [--latency-moves N] --out profile.yaml`:
// measures a camera against the reference tags of a plant (calibrate/), and its
// command-to-motion latency (calibrate/motion_latency.h; --latency-moves 0 keeps
// the --profile's), and writes a camera profile that `capture --profile` uses. The profile given with --profile
// (default: the paper's) aims the camera and supplies what is not measured.
// The password of a real camera comes from PLANTSHADOW_CAMERA_PASSWORD or
// --credentials FILE (mode 0600), never from the command line.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "capture_options.h"
#include "command.h"
#include "plantshadow/calibrate/axis_calibration.h"
#include "plantshadow/calibrate/motion_latency.h"
#include "plantshadow/calibrate/zoom_calibration.h"
#include "plantshadow/capture/camera_source.h"
#include "plantshadow/capture/capture.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scenarios.h"

namespace plantshadow::cli {
namespace {

struct CalibrateArgs {
  CameraFlags camera;
  std::string plant_file;
  std::string scenario;
  std::string camera_pose;
  std::string profile;
  std::string out;
  std::optional<unsigned> seed;
  bool marks_at_expected_pose = false;
  int repeats = 0;
  int latency_moves = 5;
};

Result<Rigid3d> ParsePose(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (...) {
      return MakeError(ErrorCode::kInvalidArgument, "--camera-pose '" + text + "': '" + item + "' is not a number");
    }
  }
  if (v.size() != 6)
    return MakeError(ErrorCode::kInvalidArgument,
                     "--camera-pose '" + text + "': expected X,Y,Z,ROLL_DEG,PITCH_DEG,YAW_DEG (6 numbers)");
  // The plant file's convention (plant_file.h): Rz(yaw) * Ry(pitch) * Rx(roll).
  const Eigen::Matrix3d r = RotZ(DegToRad(v[5])) * RotY(DegToRad(v[4])) * RotX(DegToRad(v[3]));
  return Rigid3d(r, Eigen::Vector3d(v[0], v[1], v[2]));
}

void AddCommon(CLI::App* app, CalibrateArgs& a) {
  a.camera.AddTo(*app);
  app->add_option("--plant", a.plant_file, "Plant file whose tags are the references");
  app->add_option("--scenario", a.scenario, "Built-in scenario instead of --plant");
  app->add_option("--camera-pose", a.camera_pose,
                  "The camera's surveyed pose X,Y,Z,ROLL_DEG,PITCH_DEG,YAW_DEG (default: the simulation's truth)");
  app->add_option("--profile", a.profile, "Initial camera profile (default: the paper's calibration)");
  app->add_option("--out", a.out, "Camera profile to write (YAML)")->required();
  app->add_option("--seed", a.seed, "Seed of the virtual camera");
  app->add_flag("--marks-at-expected-pose", a.marks_at_expected_pose,
                "Use the measure marks at their expected poses as references too (a layout placed for calibration)");
  app->add_option("--repeats", a.repeats, "Repetitions per measurement (default: the procedure's)");
  app->add_option("--latency-moves", a.latency_moves,
                  "Moves that measure the command-to-motion latency (0: keep the --profile's)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
}

// Axis calibration (backlash, repeatability, Eq. 23, offsets), printed; the profile it gives.
Result<CameraProfile> CalibrateAndPrintAxes(PtzCamera& camera, const AprilTagDetector& detector,
                                            const ReferenceLayout& layout, const CameraProfile& initial,
                                            const CalibrateArgs& a) {
  AxisCalibrationOptions options;
  if (a.repeats > 0) {
    options.backlash_repeats = a.repeats;
    options.repeatability_repeats = std::max(2, a.repeats);
  }
  auto result = CalibrateAxes(camera, detector, layout, initial, options);
  if (!result.ok()) return result.error();
  const AxisCalibrationResult& r = *result;
  std::cout << "axis calibration of " << camera.Describe() << " against " << layout.tags.size()
            << " reference tags (camera pose: " << layout.pose_source << ")\n"
            << std::setprecision(4) << "  reference tag " << r.reference_tag_id << " (" << r.reference_owner << ")\n"
            << "  backlash: pan " << RadToDeg(r.pan_backlash) << " deg, tilt " << RadToDeg(r.tilt_backlash) << " deg\n";
  for (const RepeatabilityAtSpeed& rep : r.repeatability)
    std::cout << "  repeatability at " << std::setprecision(0) << 100 * rep.speed << " % speed (" << rep.samples
              << " approaches): range pan " << std::setprecision(4) << RadToDeg(rep.pan_range) << " / tilt "
              << RadToDeg(rep.tilt_range) << " deg; uniform-model range pan " << RadToDeg(rep.pan_uniform_range)
              << " / tilt " << RadToDeg(rep.tilt_uniform_range) << " deg\n";
  std::cout << "  Eq. 23 from " << r.pairs.size() << " tags: theta_real = theta_set + " << std::setprecision(5)
            << r.axes.tilt_slope << " theta_set + " << std::setprecision(4) << RadToDeg(r.axes.tilt_bias)
            << " deg (rms " << RadToDeg(r.tilt_fit.residual_rms) << " deg)\n"
            << "  pan offset " << RadToDeg(r.axes.pan_offset) << " deg, tilt-axis offset "
            << RadToDeg(r.axes.tilt_axis_offset) << " deg" << (r.tilt_axis_offset_fitted ? "" : " (kept)")
            << " (pan rms " << RadToDeg(r.pan_residual_rms) << " deg)\n"
            << "  camera time " << std::setprecision(1) << r.camera_seconds << " s\n";
  for (const std::string& note : r.notes) std::cout << "  note: " << note << "\n";
  return r.ApplyTo(initial);
}

// Zoom calibration (focal length per zoom step), printed; the profile it gives.
Result<CameraProfile> CalibrateAndPrintZoom(PtzCamera& camera, const AprilTagDetector& detector,
                                            const ReferenceLayout& layout, const CameraProfile& initial,
                                            const CalibrateArgs& a) {
  ZoomCalibrationOptions options;
  if (a.repeats > 0) options.frames_per_step = a.repeats;
  auto result = CalibrateZoom(camera, detector, layout, initial, options);
  if (!result.ok()) return result.error();
  std::cout << "zoom calibration of " << camera.Describe() << " on reference tag " << result->reference_tag_id
            << "\n  zoom      focal length px   tags   rms (deg)\n";
  for (const ZoomStepFit& s : result->steps)
    std::cout << "  " << std::setw(6) << std::setprecision(0) << s.zoom << "  " << std::setw(14)
              << std::setprecision(1) << s.focal_px << "  " << std::setw(6) << s.tags << "   " << std::setprecision(5)
              << RadToDeg(s.residual_rms) << "\n";
  std::cout << "  camera time " << std::setprecision(1) << result->camera_seconds << " s\n";
  return result->ApplyTo(initial);
}

int Run(bool axes, const CalibrateArgs& a) {
  if (a.scenario.empty() == a.plant_file.empty()) return Fail("calibrate: give exactly one of --plant or --scenario");
  auto plant = a.scenario.empty() ? LoadPlantFile(a.plant_file) : LoadScenario(a.scenario);
  if (!plant.ok()) return Fail(plant.error().message);
  CameraProfile initial = DefaultCameraProfile();
  if (!a.profile.empty()) {
    auto loaded = LoadCameraProfile(a.profile);
    if (!loaded.ok()) return Fail(loaded.error().message);
    initial = *loaded;
  }
  ReferenceLayoutOptions layout_options;
  layout_options.marks_at_expected_pose = a.marks_at_expected_pose;
  if (!a.camera_pose.empty()) {
    auto pose = ParsePose(a.camera_pose);
    if (!pose.ok()) return Fail(pose.error().message);
    layout_options.plant_from_camera = *pose;
  }
  auto layout = ReferenceLayoutFromPlant(*plant, layout_options);
  if (!layout.ok()) return Fail(layout.error().message);
  auto detector = AprilTagDetector::Create(DetectorOptionsFor(*plant, initial));
  if (!detector.ok()) return Fail(detector.error().message);
  CameraRequest request = a.camera.ToRequest();
  request.open.seed = a.seed;
  auto cameras = MakeCameraSource(*plant, request);
  if (!cameras.ok()) return Fail(cameras.error().message);
  auto camera = (*cameras)(0, 0.0);
  if (!camera.ok()) return Fail(camera.error().message);
  std::cout << std::fixed;
  if (a.latency_moves > 0) {
    MotionLatencyOptions latency_options;
    latency_options.moves = a.latency_moves;
    auto latency = MeasureMotionLatency(**camera, latency_options);
    if (!latency.ok()) return Fail(latency.error().message);
    initial = latency->ApplyTo(initial);
    std::cout << "command-to-motion latency of " << (*camera)->Describe() << " over " << latency->samples_s.size()
              << " moves: median " << std::setprecision(3) << latency->median_s << " s, max " << latency->max_s
              << " s (capture then waits " << MotionStartTimeout(initial, 2.0) << " s for a move to begin)\n";
  }
  auto profile = axes ? CalibrateAndPrintAxes(**camera, *detector, *layout, initial, a)
                      : CalibrateAndPrintZoom(**camera, *detector, *layout, initial, a);
  if (!profile.ok()) return Fail(profile.error().message);
  const Status saved = SaveCameraProfile(a.out, *profile);
  if (!saved.ok()) return Fail(saved.error().message);
  std::cout << "written to " << a.out << "\n";
  return 0;
}

RunFn SetupCalibrate(CLI::App& sub) {
  sub.require_subcommand(1);
  auto axes_args = std::make_shared<CalibrateArgs>();
  auto zoom_args = std::make_shared<CalibrateArgs>();
  CLI::App* axes = sub.add_subcommand("axes", "Backlash, repeatability, Eq. 23, pan and tilt-axis offsets");
  CLI::App* zoom = sub.add_subcommand("zoom", "Focal length per zoom step (a zoom table)");
  AddCommon(axes, *axes_args);
  AddCommon(zoom, *zoom_args);
  return [axes, axes_args, zoom_args] { return Run(axes->parsed(), axes->parsed() ? *axes_args : *zoom_args); };
}

}  // namespace

PLANTSHADOW_COMMAND(calibrate, "calibrate", "Calibrate a camera's axes or zoom against reference tags; writes a profile",
                    SetupCalibrate);

}  // namespace plantshadow::cli
