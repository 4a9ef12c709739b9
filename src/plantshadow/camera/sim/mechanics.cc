#include "plantshadow/camera/sim/mechanics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "plantshadow/camera/ptz_position.h"
#include "plantshadow/camera/sim/sim_intrinsics.h"
#include "plantshadow/core/units.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

namespace {

Status Positive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    return MakeError(ErrorCode::kInvalidArgument, std::string("simulation.mechanics.") + field +
                                                      ": expected a finite value > 0, got " + std::to_string(value));
  }
  return Status::Ok();
}

Status NonNegative(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    return MakeError(ErrorCode::kInvalidArgument, std::string("simulation.mechanics.") + field +
                                                      ": expected a finite value >= 0, got " + std::to_string(value));
  }
  return Status::Ok();
}

Status Finite(double value, const char* field) {
  if (!std::isfinite(value)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     std::string("simulation.mechanics.") + field + ": expected a finite value");
  }
  return Status::Ok();
}

}  // namespace

Status CheckMechanicsModel(const MechanicsModel& m) {
  PS_RETURN_IF_ERROR(NonNegative(m.pan_backlash_deg, "pan_backlash_deg"));
  PS_RETURN_IF_ERROR(NonNegative(m.tilt_backlash_deg, "tilt_backlash_deg"));
  PS_RETURN_IF_ERROR(NonNegative(m.repeatability_at_full_speed_deg, "repeatability_at_full_speed_deg"));
  PS_RETURN_IF_ERROR(NonNegative(m.repeatability_at_min_speed_deg, "repeatability_at_min_speed_deg"));
  PS_RETURN_IF_ERROR(Finite(m.tilt_error_slope, "tilt_error_slope"));
  if (std::abs(m.tilt_error_slope) >= 0.5) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "simulation.mechanics.tilt_error_slope: expected |a| < 0.5 (Eq. 23; the paper has 0.0132)");
  }
  PS_RETURN_IF_ERROR(Finite(m.tilt_error_offset_deg, "tilt_error_offset_deg"));
  PS_RETURN_IF_ERROR(Finite(m.tilt_axis_offset_deg, "tilt_axis_offset_deg"));
  PS_RETURN_IF_ERROR(Finite(m.pan_offset_deg, "pan_offset_deg"));
  PS_RETURN_IF_ERROR(Positive(m.readout_resolution_deg, "readout_resolution_deg"));
  PS_RETURN_IF_ERROR(Positive(m.min_speed_deg_s, "min_speed_deg_s"));
  PS_RETURN_IF_ERROR(Positive(m.max_speed_deg_s, "max_speed_deg_s"));
  if (m.max_speed_deg_s < m.min_speed_deg_s) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "simulation.mechanics.max_speed_deg_s: expected >= min_speed_deg_s");
  }
  PS_RETURN_IF_ERROR(Positive(m.acceleration_deg_s2, "acceleration_deg_s2"));
  PS_RETURN_IF_ERROR(NonNegative(m.settle_time_s, "settle_time_s"));
  PS_RETURN_IF_ERROR(NonNegative(m.zoom_travel_time_s, "zoom_travel_time_s"));
  PS_RETURN_IF_ERROR(NonNegative(m.command_latency_s, "command_latency_s"));
  PS_RETURN_IF_ERROR(Positive(m.frame_rate_hz, "frame_rate_hz"));
  PS_RETURN_IF_ERROR(NonNegative(m.stream_latency_s, "stream_latency_s"));
  PS_RETURN_IF_ERROR(NonNegative(m.rest_report_lead_s, "rest_report_lead_s"));
  return Status::Ok();
}

double AxisSpeedDegPerS(const MechanicsModel& m, double f) {
  PS_CHECK(f > 0.0 && f <= 1.0, "speed fraction must be in (0, 1]");
  const double s = std::max(0.0, (100.0 * f - 1.0) / 99.0);
  return m.min_speed_deg_s + (m.max_speed_deg_s - m.min_speed_deg_s) * s;
}

double RepeatabilityRangeDeg(const MechanicsModel& m, double f) {
  PS_CHECK(f > 0.0 && f <= 1.0, "speed fraction must be in (0, 1]");
  const double s = std::max(0.0, (f - 0.01) / 0.99);
  return m.repeatability_at_min_speed_deg + (m.repeatability_at_full_speed_deg - m.repeatability_at_min_speed_deg) * s;
}

double TrapezoidalMoveTime(double d, double v, double a) {
  PS_CHECK(d >= 0.0 && v > 0.0 && a > 0.0, "distance >= 0, speed and acceleration > 0");
  if (d >= v * v / a) return d / v + v / a;
  return 2.0 * std::sqrt(d / a);
}

double TrapezoidalProgress(double d, double v, double a, double tau) {
  PS_CHECK(d >= 0.0 && v > 0.0 && a > 0.0, "distance >= 0, speed and acceleration > 0");
  const double total = TrapezoidalMoveTime(d, v, a);
  if (tau <= 0.0) return 0.0;
  if (tau >= total) return d;
  const double t_acc = d >= v * v / a ? v / a : 0.5 * total;  // end of the acceleration
  if (tau <= t_acc) return 0.5 * a * tau * tau;
  if (tau >= total - t_acc) return d - 0.5 * a * (total - tau) * (total - tau);
  return 0.5 * a * t_acc * t_acc + v * (tau - t_acc);  // cruise
}

double Eq23TrueTiltDeg(const MechanicsModel& m, double set_tilt_deg) {
  return set_tilt_deg + m.tilt_error_slope * set_tilt_deg + m.tilt_error_offset_deg;
}

PtzMechanics::PtzMechanics(const MechanicsModel& model, unsigned seed) : model_(model), rng_(seed) {
  PS_CHECK(CheckMechanicsModel(model).ok(), "mechanics model must pass CheckMechanicsModel()");
}

double PtzMechanics::Quantise(double deg) const {
  const double r = model_.readout_resolution_deg;
  return std::round(deg / r) * r;
}

Result<double> PtzMechanics::Move(const PtzPosition& target, double speed) {
  if (!std::isfinite(target.pan) || !std::isfinite(target.tilt) || !std::isfinite(target.zoom)) {
    return MakeError(ErrorCode::kInvalidArgument, "PTZ command: pan, tilt and zoom must be finite numbers");
  }
  if (!(speed > 0.0 && speed <= 1.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "PTZ command: speed must be a fraction in (0, 1], got " + std::to_string(speed));
  }
  const double tilt_deg = RadToDeg(target.tilt);
  if (tilt_deg < -90.0 - 1e-9 || tilt_deg > 1e-9) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "PTZ command: tilt " + std::to_string(tilt_deg) + " deg is outside the camera's range -90..0 deg");
  }
  if (target.zoom < kSimMinZoom || target.zoom > kSimMaxZoom) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "PTZ command: zoom " + std::to_string(target.zoom) + " is outside the camera's range 1..9999");
  }
  const double new_pan = WrapDeg(Quantise(RadToDeg(target.pan)));
  const double new_tilt = std::clamp(Quantise(tilt_deg), -90.0, 0.0);
  const double new_zoom = std::round(target.zoom);

  const double d_pan = WrapDeg(new_pan - pan_.set_deg);  // the shorter way round
  const double d_tilt = new_tilt - tilt_.set_deg;
  const double v = AxisSpeedDegPerS(model_, speed);
  const double a = model_.acceleration_deg_s2;
  const double t_pan = TrapezoidalMoveTime(std::abs(d_pan), v, a);
  const double t_tilt = TrapezoidalMoveTime(std::abs(d_tilt), v, a);
  const double t_zoom = model_.zoom_travel_time_s * std::abs(new_zoom - zoom_) / (kSimMaxZoom - kSimMinZoom);

  const double range = RepeatabilityRangeDeg(model_, speed);
  std::uniform_real_distribution<double> scatter(-0.5 * range, 0.5 * range);
  // Draw both axes' scatter every move so the sequence of draws does not depend
  // on which axis moved; apply it only to the axes that moved.
  const double s_pan = scatter(rng_);
  const double s_tilt = scatter(rng_);
  if (d_pan != 0.0) {
    pan_.direction = d_pan > 0.0 ? +1 : -1;
    pan_.scatter_deg = s_pan;
  }
  if (d_tilt != 0.0) {
    tilt_.direction = d_tilt > 0.0 ? +1 : -1;
    tilt_.scatter_deg = s_tilt;
  }
  pan_.set_deg = new_pan;
  tilt_.set_deg = new_tilt;
  zoom_ = new_zoom;
  return std::max({t_pan, t_tilt, t_zoom});
}

PtzPosition PtzMechanics::Reported() const {
  PtzPosition p;
  p.pan = DegToRad(pan_.set_deg);
  p.tilt = DegToRad(tilt_.set_deg);
  p.zoom = zoom_;
  return p;
}

PanTilt PtzMechanics::TrueAxes() const {
  const double pan_deg = pan_.set_deg + model_.pan_offset_deg - 0.5 * model_.pan_backlash_deg * pan_.direction +
                         pan_.scatter_deg;
  const double tilt_deg = Eq23TrueTiltDeg(model_, tilt_.set_deg) - 0.5 * model_.tilt_backlash_deg * tilt_.direction +
                          tilt_.scatter_deg;
  return {DegToRad(pan_deg), DegToRad(tilt_deg)};
}

Eigen::Matrix3d PtzMechanics::TrueCameraFromView() const {
  return CameraFromViewRotation(TrueAxes()) * RotY(DegToRad(model_.tilt_axis_offset_deg));
}

}  // namespace plantshadow
