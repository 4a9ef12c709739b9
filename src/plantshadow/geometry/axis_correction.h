// Axis correction of a PTZ camera: the true optical-axis angles from the
// angles the camera reports (or was set to), and back.
//
//   pan_1  = pan_set + pan_offset
//   tilt_1 = tilt_set + a * tilt_set + b + tilt_offset          (paper Eq. 23)
//   optical axis in C:  d = Rz(pan_1) * (cos c * sin th_1,  sin c,  cos c * cos th_1),
//                       th_1 = tilt_1 + pi/2 (the polar angle from +z, bearing.h)
//   true (pan, tilt) = the angles of d (PanTiltFromBearing, with the pan kept
//                      continuous: pan_true = pan_1 + atan2(sin c, cos c * sin th_1)).
//
// Angles are radians on our PanTilt scale (bearing.h): tilt 0 at the horizon,
// -pi/2 straight down along +z of C. That is the Axis tilt scale, so the
// paper's Eq. 23, theta_real = theta_set + 0.0132 * theta_set + 1.241 (degrees),
// is a = 0.0132 (dimensionless, the same in radians) and b = 1.241 deg.
// `tilt_offset` is a second additive tilt zero (e.g. a later re-zeroing); it is
// not separable from b by any fit, so FitTiltCorrection returns their sum as b.
//
// Tilt-axis offset c (`tilt_axis_offset`, the paper's 0.06 deg, section 4.1):
// the optical axis is not perpendicular to the tilt axis (a collimation error
// in theodolite terms). It is modelled as a constant rotation of the optical
// axis by c about the view's image-y axis, toward image right (+x of V, the
// direction of increasing pan). So at tilt -90 deg the optical axis is c away
// from the pan axis, and panning makes the image turn about a point off the
// image centre, as the paper observed. An offset in the tilt plane instead is
// a tilt zero error: put it in `tilt_offset`. With c != 0 the directions within
// c of the pan axis cannot be reached; ReportedFromTrue returns the nadir
// setting for those (the nearest reachable axis) and `Reachable` tells them.
//
// Preconditions: Check() ok (|a| < 0.5, finite offsets, |c| < 10 deg).
// TrueFromReported and ReportedFromTrue are inverse to 1e-12 for reported
// tilts whose corrected polar angle th_1 lies in [0, pi) (for c = 0 the model is
// linear and exactly invertible everywhere).
#pragma once

#include <utility>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/bearing.h"

namespace plantshadow {

struct AxisCorrection {
  double tilt_slope = 0.0;        // a of Eq. 23, dimensionless
  double tilt_bias = 0.0;         // b of Eq. 23, radians
  double tilt_offset = 0.0;       // an extra additive tilt zero, radians
  double pan_offset = 0.0;        // radians: pan_true = pan_set + pan_offset (+ collimation)
  double tilt_axis_offset = 0.0;  // c, radians (see header comment)

  // The paper's calibration of the Axis M5525-E (Eq. 23 and section 4.1).
  static AxisCorrection Paper();

  PanTilt TrueFromReported(const PanTilt& reported) const;
  PanTilt ReportedFromTrue(const PanTilt& true_angles) const;
  // False for true directions within c of the pan axis (not reachable with c != 0).
  bool Reachable(const PanTilt& true_angles) const;
  Status Check() const;
};

// Least-squares line reference - set = a * set + b over the pairs (radians).
struct AxisCorrectionFit {
  double tilt_slope = 0.0;    // a
  double tilt_bias = 0.0;     // b, radians
  double residual_rms = 0.0;  // radians
  int num_pairs = 0;
};

// Fits Eq. 23 to (set tilt, reference tilt) pairs, radians. Errors: fewer than
// 2 pairs, a non-finite value (names the pair), all set angles equal.
Result<AxisCorrectionFit> FitTiltCorrection(const std::vector<std::pair<double, double>>& set_and_reference_tilt);

struct PanOffsetFit {
  double pan_offset = 0.0;    // radians, reference - set
  double residual_rms = 0.0;  // radians
  int num_pairs = 0;
};

// Fits a constant pan offset to (set pan, reference pan) pairs, radians; the
// differences are wrapped to (-pi, pi] about their circular mean, so a pair
// across the +-180 deg seam counts correctly. Errors: no pair, a non-finite value.
Result<PanOffsetFit> FitPanOffset(const std::vector<std::pair<double, double>>& set_and_reference_pan);

}  // namespace plantshadow
