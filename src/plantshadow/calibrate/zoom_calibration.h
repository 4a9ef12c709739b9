// Zoom calibration: the focal length at each of several zoom steps from tags of
// known size and position, giving a ZoomModel table (camera/zoom_model.h).
//
// For tag corners X_i (reference_layout.h, the detected quad's corners) seen from
// the camera centre t, the angle between two corners' directions,
//   A_ij = angle(X_i - t, X_j - t),
// does not depend on where the camera points. In the image, the angle between the
// pixel rays r_i(f) = ((u_i - cx) / f, (v_i - cy) / f, 1) is a_ij(f); it falls
// monotonically with f. Per zoom step,
//   f = argmin_f  sum over frames, tags, corner pairs (a_ij(f) - A_ij)^2
// (golden-section search in log f). Independent of the axes' errors (Eq. 23,
// backlash), of the view's rotation and of the tag's orientation; needs the camera
// centre and the tag corners. Assumed: square pixels (fy = fx), the principal point
// at the image centre ((W-1)/2, (H-1)/2), no lens distortion (k1 = k2 = 0) — true of
// the virtual camera; for a real lens at the wide end these assumptions limit the
// result (distortion shrinks a_ij toward the image border).
//
// Procedure: the reference tag is the one nearest the camera among those whose quad
// at the initial profile's longest focal length stays within max_quad_fraction of
// the image height; at each zoom step the camera is set (from below, initial profile)
// to centre it, `frames_per_step` frames are taken and every reference tag seen
// whose quad spans at least min_quad_px contributes.
// Errors: camera errors; the tag not seen at a step; focal lengths not increasing
// with the zoom (ZoomModel::FromTable's rule).
#pragma once

#include <vector>

#include "plantshadow/calibrate/reference_layout.h"
#include "plantshadow/calibrate/tag_sighting.h"
#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/camera/zoom_model.h"

namespace plantshadow {

struct ZoomCalibrationOptions {
  std::vector<double> zoom_steps = {1, 1250, 2500, 3750, 5000, 6250, 7500, 8750, 9999};
  int frames_per_step = 2;
  double min_quad_px = 14.0;
  double max_quad_fraction = 0.5;
  double approach_speed = 0.01;
  double approach_offset_deg = 0.5;
  Status Check() const;
};

struct ZoomStepFit {
  double zoom = 0.0;         // reported zoom step
  double focal_px = 0.0;
  int tags = 0;              // tag sightings used (over all frames)
  double residual_rms = 0.0; // radians, of a_ij - A_ij
};

struct ZoomCalibrationResult {
  int reference_tag_id = -1;
  std::vector<ZoomStepFit> steps;
  ZoomModel model = ZoomModel::AxisM5525E();
  double camera_seconds = 0.0;

  CameraProfile ApplyTo(CameraProfile profile) const {
    profile.zoom = model;
    return profile;
  }
};

// The focal length (pixels) that best explains the corner angles of `sightings`
// (pairs of detected corners and their known plant positions). Exposed for tests.
struct CornerSighting {
  std::array<Eigen::Vector2d, 4> pixels;
  std::array<Eigen::Vector3d, 4> directions_in_camera;  // unit
};
double FitFocalLength(const std::vector<CornerSighting>& sightings, double cx, double cy, double* residual_rms);

Result<ZoomCalibrationResult> CalibrateZoom(PtzCamera& camera, const AprilTagDetector& detector,
                                            const ReferenceLayout& layout, const CameraProfile& initial,
                                            const ZoomCalibrationOptions& options = {});

}  // namespace plantshadow
