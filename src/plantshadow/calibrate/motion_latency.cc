#include "plantshadow/calibrate/motion_latency.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "plantshadow/camera/ptz_position.h"
#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

// The pan step's sign for move k: alternating, but inside a bounded pan range.
double StepSign(int k, double pan, double step, const PtzLimits& limits) {
  const double sign = k % 2 == 0 ? 1.0 : -1.0;
  if (limits.endless_pan) return sign;
  if (pan + sign * step > limits.max_pan) return -1.0;
  if (pan + sign * step < limits.min_pan) return 1.0;
  return sign;
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", s);
  return buf;
}

// Seconds from the camera's answer to the command until a reading differs from `rest`.
Result<double> TimeToFirstMotion(PtzCamera& camera, const PtzPosition& rest, const PtzPosition& target,
                                 const MotionLatencyOptions& options) {
  Clock& clock = camera.clock();
  PS_RETURN_IF_ERROR(camera.MoveAbsolute(target, options.speed));
  // From here, as the drivers' wait for the motion to begin (rest_wait.h) counts.
  const double t0 = clock.Now();
  while (true) {
    auto p = camera.GetPosition();
    if (!p.ok()) return p.error();
    const double t = clock.Now();
    if (!SamePosition(*p, rest)) return t - t0;
    if (t - t0 > options.timeout_s) {
      return MakeError(ErrorCode::kTimeout, "calibrate: camera " + camera.Describe() +
                                                " showed no motion within " + Seconds(options.timeout_s) +
                                                " s of the command to " + FormatPosition(target) +
                                                " (still at " + FormatPosition(*p) + ")");
    }
    clock.SleepFor(options.poll_interval_s);
  }
}

}  // namespace

Status MotionLatencyOptions::Check() const {
  if (moves < 1 || !(step_deg > 0 && step_deg <= 90) || !(speed > 0 && speed <= 1) ||
      !(poll_interval_s > 0) || !(timeout_s > 0)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        "MotionLatencyOptions: moves >= 1, step_deg in (0, 90], speed in (0, 1], poll_interval_s > 0 "
        "and timeout_s > 0 are required");
  }
  return Status::Ok();
}

CameraProfile MotionLatencyResult::ApplyTo(CameraProfile profile) const {
  profile.motion_start_latency_s = max_s;
  profile.motion_start_latency_median_s = median_s;
  return profile;
}

Result<MotionLatencyResult> MeasureMotionLatency(PtzCamera& camera, const MotionLatencyOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  auto limits = camera.GetLimits();
  if (!limits.ok()) return limits.error();
  MotionLatencyResult result;
  for (int k = 0; k < options.moves; ++k) {
    auto rest = camera.GetPosition();
    if (!rest.ok()) return rest.error();
    PtzPosition target = *rest;
    const double step = DegToRad(options.step_deg);
    target.pan = std::remainder(rest->pan + StepSign(k, rest->pan, step, *limits) * step, 2 * kPi);
    auto latency = TimeToFirstMotion(camera, *rest, target, options);
    if (!latency.ok()) return latency.error();
    result.samples_s.push_back(*latency);
    PS_RETURN_IF_ERROR(camera.WaitUntilIdle(30.0));
  }
  std::vector<double> sorted = result.samples_s;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  result.median_s = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  result.max_s = sorted.back();
  return result;
}

}  // namespace plantshadow
