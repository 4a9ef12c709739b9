// The virtual camera's pan/tilt/zoom mechanics: timing and pointing errors.
//
// Contract. Given a command (pan, tilt, zoom, speed fraction f in (0, 1]) the
// mechanics quantise the set position to the readout resolution, say how long the
// move takes, and give the TRUE orientation of the optical axis afterwards:
//
//   reported pan  = round(pan_cmd / res) * res          (res = 0.01 deg; pan wrapped to (-180, 180])
//   true pan      = reported pan + pan_offset + backlash_pan(dir) + scatter_pan
//   true tilt     = t + a * t + b + backlash_tilt(dir) + scatter_tilt,  t = reported tilt   (Eq. 23)
//   camera_from_view_true = CameraFromViewRotation(true pan, true tilt) * Ry(tilt_axis_offset)
//
// - Eq. 23 (Hermann et al. 2023, section 4.1) is the paper's regression of the REAL
//   tilt on the SET tilt, in degrees on the camera's tilt scale (0 horizon, -90
//   down): theta_real = theta_set + 0.0132 theta_set + 1.241. The simulator applies
//   it in that same direction (set -> true); the capture software compensates with
//   the same formula (set -> real), so a correct compensation removes it exactly.
// - Backlash (sign convention): the axis lags behind the direction it last moved
//   in. After a move toward increasing angle the true angle is set - backlash/2,
//   after a move toward decreasing angle set + backlash/2; the two directions
//   differ by `*_backlash_deg` (paper: 0.04 deg between the medians of pan). An axis
//   that does not move keeps its last direction; at power-on the direction is +.
// - Repeatability: per move and per moving axis, a uniform draw in [-R/2, R/2] with
//   R(f) linear in the speed fraction from R(0.01) = 0.02 deg to R(1) = 0.11 deg (the
//   paper's ranges at 1 % and 100 % speed); f < 0.01 uses R(0.01). Seeded.
// - Tilt-axis offset (0.06 deg, the paper's eccentric rotation at tilt -90): modelled
//   as a collimation error, a rotation of the view about its image-down axis, so
//   the optical axis misses the pan axis by that angle at -90 and acts as a pan
//   offset at the horizon. (A tilt-direction offset would be part of Eq. 23's b.)
// - Speed: f -> v(f) = v_min + (v_max - v_min) * max(0, (100 f - 1) / 99) deg/s, i.e.
//   Axis' VAPIX speed 1..100 (= 100 f) linearly onto 1.8..150 deg/s. Pan and tilt
//   move together at v(f) with a trapezoidal profile (acceleration a):
//   T(D) = D / v + v / a if D >= v^2 / a, else 2 sqrt(D / a). Pan takes the shorter
//   way round the endless axis. Zoom travel: zoom_travel_time_s * |dz| / 9998. The
//   motion lasts the longest of the three; settle time and latencies are added by
//   the camera (sim_ptz_camera.h).
// Preconditions: a model that passes CheckMechanicsModel().
#pragma once

#include <random>

#include <Eigen/Core>

#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/core/error.h"
#include "plantshadow/geometry/bearing.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

Status CheckMechanicsModel(const MechanicsModel& model);

// Axis speed in deg/s for the speed fraction f in (0, 1].
double AxisSpeedDegPerS(const MechanicsModel& model, double speed_fraction);
// Repeatability range R(f) in degrees.
double RepeatabilityRangeDeg(const MechanicsModel& model, double speed_fraction);
// Trapezoidal move time, seconds, for `distance_deg` >= 0.
double TrapezoidalMoveTime(double distance_deg, double speed_deg_s, double acceleration_deg_s2);
// Distance covered (deg) `tau` seconds into that move: a tau^2 / 2 while
// accelerating, then v per second, then D - a (T - tau)^2 / 2; 0 before, D after.
double TrapezoidalProgress(double distance_deg, double speed_deg_s, double acceleration_deg_s2, double tau_s);
// Eq. 23: the true tilt (deg) for a set tilt (deg).
double Eq23TrueTiltDeg(const MechanicsModel& model, double set_tilt_deg);

class PtzMechanics {
 public:
  // Starts at rest at (0, 0, zoom 1), last move direction + on both axes.
  PtzMechanics(const MechanicsModel& model, unsigned seed);

  // Validates and executes a command; returns the motion's duration in seconds.
  // Bad commands (NaN, tilt outside [-90, 0] deg, zoom outside 1..9999, speed not
  // in (0, 1]) are a kInvalidArgument error, like a camera's "Error:" reply.
  Result<double> Move(const PtzPosition& target, double speed_fraction);

  // What the camera reports: the set position, quantised (pan wrapped).
  PtzPosition Reported() const;
  // The true pan and tilt of the axes, radians (errors applied; not the collimation).
  PanTilt TrueAxes() const;
  // The true rotation C <- V of the optical frame (collimation included).
  Eigen::Matrix3d TrueCameraFromView() const;
  const MechanicsModel& model() const { return model_; }

 private:
  struct Axis {
    double set_deg = 0.0;
    int direction = +1;
    double scatter_deg = 0.0;
  };
  double Quantise(double deg) const;

  MechanicsModel model_;
  std::mt19937_64 rng_;
  Axis pan_;
  Axis tilt_;
  double zoom_ = 1.0;
};

}  // namespace plantshadow
