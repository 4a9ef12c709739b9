// Personalities of real cameras for the protocol emulator: how a camera of that
// kind behaves where the protocols leave it free (ONVIF Core 2.x / PTZ Service
// Specification, Axis VAPIX), so that the drivers are tested against behaviour
// they did not write themselves.
//
//   blocking       the team's first emulator: a command during a move ends the
//                  previous move at once, every empty POST gets a Digest challenge,
//                  faults in HTTP 400, MoveStatus IDLE/MOVING (the default)
//   axis-m5525e-vapix   VAPIX; moves non-blocking (the newest command wins from where
//                  the camera is), motion starts 300 ms after the command, pan
//                  outside -180..180 refused with "Error:"
//   axis-onvif     ONVIF; non-blocking, motion starts 600 ms after the command, an
//                  empty POST answered 400, faults in HTTP 500 with nested subcodes,
//                  WS-UsernameToken advertised
//   generic-onvif  ONVIF; non-blocking, 300 ms start, MoveStatus UNKNOWN always,
//                  GetStatus in the profile's default generic space over the
//                  camera's own tilt range (-90..+20 deg), whitespace around every
//                  xs:anyURI, PTZStatus without Zoom (a pan-tilt reading only)
//   strict-onvif   ONVIF; non-blocking, 1 s start, an empty POST answered 500, faults
//                  in 500 with subcodes, no MoveStatus at all, WS-UsernameToken
//                  advertised, only the PRE_AUTH calls answered without credentials
//   digest-onvif   ONVIF; only HTTP Digest (UsernameToken="false" advertised, a
//                  WS-UsernameToken ignored: every other call needs the HTTP
//                  Authorization), SHA-256 challenges, nonces stale after 2 s
//                  (wall), nc replay refused, an empty POST answered 400 (so
//                  libcurl's own Digest, which probes body-less, cannot log in),
//                  faults in 500, non-blocking, 600 ms start
// Times are camera seconds: the emulator plays them back over time_scale like moves.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "plantshadow/core/error.h"

namespace plantshadow {

struct EmulatorBehaviour {
  // A command during a move: false ends the previous move at once (it "arrives");
  // true (ONVIF PTZ: moves are non-blocking) starts the new move from where the
  // camera is, so the previous target is never reached.
  bool newest_command_wins = false;
  double motion_start_delay_s = 0;  // camera seconds between a command and the first motion
  int empty_post_status = 401;      // answer to a POST without a body (401: a Digest challenge)
  int fault_http_status = 400;      // HTTP status of SOAP faults (the Core example uses 500)
  bool nested_fault_subcodes = false;  // ter:InvalidArgVal / ter:InvalidPosition for a bad move
  enum class MoveStatusMode { kIdleMoving, kUnknown, kAbsent };
  MoveStatusMode move_status = MoveStatusMode::kIdleMoving;
  bool status_in_default_space = false;  // GetStatus in the profile's default space, not the last move's
  std::optional<double> tilt_max_deg;    // the camera's own upper tilt limit (unset: the virtual camera's)
  bool whitespace_in_uris = false;       // " http://... " in XAddr and Uri (allowed by xs:anyURI)
  bool zoom_in_status = true;            // false: PTZStatus/Position without Zoom
  bool vapix_pan_range_checked = false;  // VAPIX pan outside -180..180: "Error:" (a real Axis)
  bool advertise_username_token = false;  // GetServices: device Security UsernameToken="true"
  bool ws_security_only = false;          // HTTP Digest not offered for SOAP (401 never answered)
  bool http_digest_only = false;          // a WS-UsernameToken is ignored: HTTP Digest or 401
  std::string digest_algorithm = "MD5";   // of the challenges: "MD5" or "SHA-256"
  double digest_nonce_lifetime_s = 300;   // wall seconds; then stale=true
};

struct Personality {
  std::string name;
  bool onvif = false;  // the protocol it speaks
  EmulatorBehaviour behaviour;
};

// The names above; "blocking" is the default behaviour.
const std::vector<Personality>& Personalities();
Result<Personality> FindPersonality(const std::string& name);

}  // namespace plantshadow
