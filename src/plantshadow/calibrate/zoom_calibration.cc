#include "plantshadow/calibrate/zoom_calibration.h"

#include <algorithm>
#include <cmath>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

double Cost(const std::vector<CornerSighting>& sightings, double f, double cx, double cy, int* n) {
  double cost = 0.0;
  int count = 0;
  for (const CornerSighting& s : sightings) {
    std::array<Eigen::Vector3d, 4> rays;
    for (size_t i = 0; i < 4; ++i) rays[i] = Eigen::Vector3d((s.pixels[i].x() - cx) / f, (s.pixels[i].y() - cy) / f, 1.0);
    for (size_t i = 0; i < 4; ++i)
      for (size_t j = i + 1; j < 4; ++j) {
        const double r = Angle(rays[i], rays[j]) - Angle(s.directions_in_camera[i], s.directions_in_camera[j]);
        cost += r * r;
        ++count;
      }
  }
  if (n) *n = count;
  return cost;
}

}  // namespace

Status ZoomCalibrationOptions::Check() const {
  if (zoom_steps.size() < 2) return MakeError(ErrorCode::kInvalidArgument, "zoom calibration: need at least 2 zoom steps");
  for (size_t i = 0; i < zoom_steps.size(); ++i) {
    if (!(zoom_steps[i] >= 1.0)) return MakeError(ErrorCode::kInvalidArgument, "zoom calibration: zoom steps must be >= 1");
    if (i > 0 && !(zoom_steps[i] > zoom_steps[i - 1]))
      return MakeError(ErrorCode::kInvalidArgument, "zoom calibration: zoom steps must increase");
  }
  if (frames_per_step < 1) return MakeError(ErrorCode::kInvalidArgument, "zoom calibration: frames_per_step must be >= 1");
  if (!(min_quad_px >= 4.0)) return MakeError(ErrorCode::kInvalidArgument, "zoom calibration: min_quad_px must be >= 4");
  if (!(max_quad_fraction > 0.0 && max_quad_fraction <= 1.0))
    return MakeError(ErrorCode::kInvalidArgument, "zoom calibration: max_quad_fraction must be in (0, 1]");
  if (!(approach_speed > 0.0 && approach_speed <= 1.0))
    return MakeError(ErrorCode::kInvalidArgument, "zoom calibration: approach_speed must be in (0, 1]");
  if (!(approach_offset_deg > 0.0 && approach_offset_deg <= 10.0))
    return MakeError(ErrorCode::kInvalidArgument, "zoom calibration: approach_offset_deg must be in (0, 10]");
  return Status::Ok();
}

double FitFocalLength(const std::vector<CornerSighting>& sightings, double cx, double cy, double* residual_rms) {
  PS_CHECK(!sightings.empty(), "FitFocalLength needs sightings");
  // Golden-section search on log f over 10 .. 1e6 pixels (the cost is unimodal:
  // every a_ij(f) falls monotonically with f).
  double lo = std::log(10.0), hi = std::log(1e6);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double c1 = Cost(sightings, std::exp(x1), cx, cy, nullptr), c2 = Cost(sightings, std::exp(x2), cx, cy, nullptr);
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    if (c1 < c2) {
      hi = x2;
      x2 = x1;
      c2 = c1;
      x1 = hi - g * (hi - lo);
      c1 = Cost(sightings, std::exp(x1), cx, cy, nullptr);
    } else {
      lo = x1;
      x1 = x2;
      c1 = c2;
      x2 = lo + g * (hi - lo);
      c2 = Cost(sightings, std::exp(x2), cx, cy, nullptr);
    }
  }
  const double f = std::exp(0.5 * (lo + hi));
  if (residual_rms) {
    int n = 0;
    const double cost = Cost(sightings, f, cx, cy, &n);
    *residual_rms = std::sqrt(cost / std::max(1, n));
  }
  return f;
}

namespace {

// Reference tags that fit the image at the longest focal length, nearest first.
std::vector<const ReferenceTag*> ZoomReferenceCandidates(const ReferenceLayout& layout, const Intrinsics& tele,
                                                         const ZoomCalibrationOptions& options) {
  const Eigen::Vector3d camera_centre = layout.plant_from_camera.translation;
  auto quad_px = [&](const ReferenceTag& t, double f) {
    const double edge = (t.corners_in_plant[1] - t.corners_in_plant[0]).norm();
    return f * edge / (t.centre_in_plant - camera_centre).norm();
  };
  std::vector<const ReferenceTag*> candidates;
  for (const ReferenceTag& t : layout.tags) {
    const PanTilt dir = layout.TrueDirectionOf(t);
    if (dir.tilt > 0.0 || dir.tilt < DegToRad(-80.0)) continue;
    if (quad_px(t, tele.fx) <= options.max_quad_fraction * tele.height) candidates.push_back(&t);
  }
  std::sort(candidates.begin(), candidates.end(), [&](const ReferenceTag* a, const ReferenceTag* b) {
    return (a->centre_in_plant - camera_centre).norm() < (b->centre_in_plant - camera_centre).norm();
  });
  return candidates;
}

// The reference tags' corners seen at one zoom step over frames_per_step frames
// (the first entered from below, the others at rest), with the frame size and
// the zoom the camera reported.
struct ZoomStepSightings {
  std::vector<CornerSighting> sightings;
  int width = 0;
  int height = 0;
  double reported_zoom = 0.0;
};

Result<ZoomStepSightings> SightAtZoom(PtzCamera& camera, const AprilTagDetector& detector,
                                      const ReferenceLayout& layout, const PtzPosition& target,
                                      const ZoomCalibrationOptions& options) {
  const double offset = DegToRad(options.approach_offset_deg);
  ZoomStepSightings step;
  step.reported_zoom = target.zoom;
  // At the widest steps the reference tags are ~18 px, which the decimated quad
  // search loses on sRGB frames (a real camera's too): search at full resolution;
  // a calibration has the time.
  DetectRequest full_resolution;
  full_resolution.quad_decimate = 1.0;
  for (int k = 0; k < options.frames_per_step; ++k) {
    if (k == 0) {  // enter from below; later frames are taken at rest without moving
      PS_RETURN_IF_ERROR(camera.MoveAbsolute(
          {target.pan - offset, std::max(-kPi / 2, target.tilt - offset), target.zoom}, 1.0));
      PS_RETURN_IF_ERROR(camera.WaitUntilIdle(60.0));
      PS_RETURN_IF_ERROR(camera.MoveAbsolute(target, options.approach_speed));
      PS_RETURN_IF_ERROR(camera.WaitUntilIdle(60.0));
    }
    auto frame = camera.GrabFrame();
    if (!frame.ok()) return frame.error().WithContext("zoom calibration");
    auto detections = detector.Detect(frame->image, full_resolution);
    if (!detections.ok()) return detections.error().WithContext("zoom calibration");
    step.width = frame->image.cols;
    step.height = frame->image.rows;
    step.reported_zoom = frame->position.zoom;
    for (const TagDetection& det : *detections) {
      const ReferenceTag* tag = layout.Find(det.id);
      if (!tag) continue;
      double edge = 0.0;
      for (size_t i = 0; i < 4; ++i) edge += (det.corners[(i + 1) % 4] - det.corners[i]).norm() / 4.0;
      if (edge < options.min_quad_px) continue;
      CornerSighting s;
      for (size_t i = 0; i < 4; ++i) {
        s.pixels[i] = det.corners[i];
        s.directions_in_camera[i] = layout.DirectionInCamera(tag->corners_in_plant[i]);
      }
      step.sightings.push_back(s);
    }
  }
  return step;
}

}  // namespace

Result<ZoomCalibrationResult> CalibrateZoom(PtzCamera& camera, const AprilTagDetector& detector,
                                            const ReferenceLayout& layout, const CameraProfile& initial,
                                            const ZoomCalibrationOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  PS_RETURN_IF_ERROR(initial.Check());
  const double start_time = camera.clock().Now();
  const Intrinsics tele = initial.zoom.IntrinsicsAt(initial.zoom.MaxZoom());
  const std::vector<const ReferenceTag*> candidates = ZoomReferenceCandidates(layout, tele, options);
  if (candidates.empty())
    return MakeError(ErrorCode::kNotFound, camera.Describe() + ": zoom calibration: no reference tag fits the image at "
                                                               "the longest focal length");
  const AxisCorrection predict = initial.ApproachCorrection();
  ZoomCalibrationResult result;
  std::vector<ZoomRow> rows;
  for (const ReferenceTag* reference : candidates) {
    result.steps.clear();
    rows.clear();
    bool seen_everywhere = true;
    for (double zoom : options.zoom_steps) {
      const PanTilt set = predict.ReportedFromTrue(layout.TrueDirectionOf(*reference));
      const PtzPosition target{set.pan, std::clamp(set.tilt, -kPi / 2, 0.0), zoom};
      auto seen = SightAtZoom(camera, detector, layout, target, options);
      if (!seen.ok()) return seen.error();
      if (seen->sightings.empty()) {
        seen_everywhere = false;
        result.steps.push_back({seen->reported_zoom, 0.0, 0, 0.0});
        break;
      }
      ZoomStepFit step;
      step.zoom = seen->reported_zoom;
      step.tags = static_cast<int>(seen->sightings.size());
      const double cx = (seen->width - 1) / 2.0, cy = (seen->height - 1) / 2.0;
      step.focal_px = FitFocalLength(seen->sightings, cx, cy, &step.residual_rms);
      result.steps.push_back(step);
      ZoomRow row;
      row.zoom = seen->reported_zoom;
      row.intrinsics = {step.focal_px, step.focal_px, cx, cy, 0.0, 0.0, seen->width, seen->height};
      rows.push_back(row);
    }
    if (!seen_everywhere) continue;  // try the next candidate
    result.reference_tag_id = reference->tag_id;
    auto model = ZoomModel::FromTable(rows);
    if (!model.ok()) return model.error().WithContext(camera.Describe() + ": zoom calibration");
    result.model = *model;
    result.camera_seconds = camera.clock().Now() - start_time;
    return result;
  }
  return MakeError(ErrorCode::kNotFound, camera.Describe() + ": zoom calibration: no reference tag was seen at every zoom "
                                                             "step (wrong camera pose, or the tags are too small)");
}

}  // namespace plantshadow
