// WaitUntilAtRest: the one loop that decides when a real camera has stopped after a
// move (VAPIX and ONVIF drivers), from position readings and, where the protocol
// has one, the camera's own move state.
//
// Contract:
// - Motion start first: real cameras begin a move 0.3-1 s after they accepted it
//   (ONVIF PTZ: AbsoluteMove is non-blocking) and answer IDLE, or the old position,
//   meanwhile. With `from` (where the camera was when the command left), readings
//   count only once the move has visibly begun: a reading says kMoving or differs
//   from `from` (SamePosition), or `from` already is the target (no motion to
//   wait for: within kNoMotionDeg), or rule.start_timeout_s passed without a sign
//   of motion (then the wait goes on as if it had begun; logged at debug level).
// - `read` is called every rule.poll_interval_s on `clock`. A reading counts as
//   "still" when it agrees with the one before (SamePosition) and does not say
//   kMoving; `unchanged` counts consecutive still readings.
// - At rest when the reading does not say kMoving, and either says kIdle or is
//   still, and: there is no target, or the reading is at the target (AtTarget,
//   rule.tolerance_deg; `target.zoom` as the camera can reach it), or it has been
//   still for rule.stall_polls - 1 readings (a target the camera clamped: logged
//   as "stopped ... short of the target"). kIdle alone never ends the wait away
//   from the target: cameras may answer IDLE before a just-commanded move began.
// - RestState.since: when the camera was first seen where it rests (the earlier of
//   two agreeing readings at the target, else the last reading) + settle_delay_s;
//   the loop sleeps settle_delay_s before it returns (vibration, exposure pipeline).
// - kTimeout after timeout_s, naming `what` ("camera X: GetStatus") and the last
//   reading's text; a read error is returned with context.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/core/clock.h"
#include "plantshadow/core/error.h"

namespace plantshadow {

// What the camera says about its motion (VAPIX says nothing: kUnknown).
enum class MoveState { kUnknown, kIdle, kMoving };

struct RestReading {
  PtzPosition position;
  MoveState state = MoveState::kUnknown;
  std::string text;  // for messages: the reading as the camera gave it
};

struct RestRule {
  double start_timeout_s = 2.0;  // longest wait for the first sign of motion
  double poll_interval_s = 0.02;
  double tolerance_deg = 0.02;
  int stall_polls = 10;
  double settle_delay_s = 0.15;
};

// The rule from a driver's options (VapixOptions, OnvifOptions: both have these
// five fields); `settle` false leaves the settle delay out (a wait that ends
// in another move, not a frame).
template <typename DriverOptions>
RestRule RestRuleFrom(const DriverOptions& options, bool settle) {
  RestRule rule;
  rule.start_timeout_s = options.motion_start_timeout_s;
  rule.poll_interval_s = options.poll_interval_s;
  rule.tolerance_deg = options.position_tolerance_deg;
  rule.stall_polls = options.stall_polls;
  rule.settle_delay_s = settle ? options.settle_delay_s : 0.0;
  return rule;
}

struct RestState {
  PtzPosition position;
  double since = 0;  // clock seconds, settle delay included
  bool at_target = false;
  // Seconds from the start of the wait to the first reading that showed motion
  // (-1: no motion was seen, or none was waited for).
  double motion_seen_after_s = -1;
};

// A target this close to where the camera is needs no motion (finer than any step
// the protocols report: VAPIX 1e-4 deg).
inline constexpr double kNoMotionDeg = 5e-5;

Result<RestState> WaitUntilAtRest(Clock& clock, const std::function<Result<RestReading>()>& read,
                                  const std::optional<PtzPosition>& target, const RestRule& rule, double timeout_s,
                                  const std::string& what, const std::optional<PtzPosition>& from = std::nullopt);

}  // namespace plantshadow
