// VAPIX PTZ protocol text: commands and replies of Axis' /axis-cgi/com/ptz.cgi
// (VAPIX PTZ API), as pure functions so they can be tested without a camera.
//
// - Move: "/axis-cgi/com/ptz.cgi?pan=P&tilt=T&zoom=Z&speed=S" with P, T in degrees
//   (4 decimals), Z the zoom step rounded to an integer in 1..9999, S = round(100 f)
//   clamped to 1..100 for the speed fraction f in (0, 1].
// - Replies of query=position and query=limits are "key=value" lines (CRLF or LF);
//   the reader accepts any order and unknown keys; a body that starts with "Error"
//   (any case) is the camera refusing: kCamera with the camera's text.
// - Position: pan=, tilt= (degrees), zoom= (steps) are required.
// - Limits: MinPan MaxPan MinTilt MaxTilt MinZoom MaxZoom are required; the pan is
//   endless when MaxPan - MinPan >= 359.9 deg. Speeds are not in the reply: the
//   caller's figures are kept (defaults of PtzLimits, the M5525-E's 1.8..150 deg/s).
#pragma once

#include <map>
#include <string>

#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/core/error.h"

namespace plantshadow {

std::string VapixMovePath(const PtzPosition& target, double speed_fraction);
int VapixSpeed(double speed_fraction);

// Parses "key=value" lines; `what` names the reply in errors.
Result<std::map<std::string, std::string>> ParseVapixKeyValues(const std::string& body, const std::string& what);
// Returns a kCamera error when the body is an "Error:" reply, else Ok.
Status CheckVapixErrorBody(const std::string& body, const std::string& what);

Result<PtzPosition> ParseVapixPosition(const std::string& body);
Result<PtzLimits> ParseVapixLimits(const std::string& body, const PtzLimits& defaults = {});

}  // namespace plantshadow
