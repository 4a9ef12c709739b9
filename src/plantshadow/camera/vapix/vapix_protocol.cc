#include "plantshadow/camera/vapix/vapix_protocol.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "plantshadow/camera/ptz_position.h"
#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

std::string Trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

Result<double> Number(const std::map<std::string, std::string>& kv, const std::string& key, const std::string& what) {
  auto it = kv.find(key);
  if (it == kv.end()) {
    return MakeError(ErrorCode::kProtocol, what + ": the reply has no '" + key + "=' line");
  }
  double v = 0;
  const char* begin = it->second.data();
  const char* end = begin + it->second.size();
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
    return MakeError(ErrorCode::kProtocol,
                     what + ": '" + key + "=" + it->second + "' is not a number");
  }
  return v;
}

}  // namespace

int VapixSpeed(double speed_fraction) {
  return std::clamp(static_cast<int>(std::lround(100.0 * speed_fraction)), 1, 100);
}

std::string VapixMovePath(const PtzPosition& target, double speed_fraction) {
  char buf[256];
  const long zoom = std::clamp(std::lround(target.zoom), 1L, 9999L);
  std::snprintf(buf, sizeof(buf), "/axis-cgi/com/ptz.cgi?pan=%.4f&tilt=%.4f&zoom=%ld&speed=%d",
                WrapDeg(RadToDeg(target.pan)), RadToDeg(target.tilt), zoom, VapixSpeed(speed_fraction));
  return buf;
}

Status CheckVapixErrorBody(const std::string& body, const std::string& what) {
  const std::string head = Trim(body.substr(0, std::min<std::size_t>(body.size(), 300)));
  std::string lower = head.substr(0, 5);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "error") {
    std::string text = head;
    for (char& c : text) if (c == '\n' || c == '\r') c = ' ';
    return MakeError(ErrorCode::kCamera, what + ": the camera answered '" + text + "'");
  }
  return Status::Ok();
}

Result<std::map<std::string, std::string>> ParseVapixKeyValues(const std::string& body, const std::string& what) {
  PS_RETURN_IF_ERROR(CheckVapixErrorBody(body, what));
  std::map<std::string, std::string> kv;
  std::size_t start = 0;
  int line_no = 0;
  while (start < body.size()) {
    std::size_t end = body.find('\n', start);
    if (end == std::string::npos) end = body.size();
    const std::string line = Trim(body.substr(start, end - start));
    start = end + 1;
    ++line_no;
    if (line.empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos || eq == 0) {
      return MakeError(ErrorCode::kProtocol, what + ": line " + std::to_string(line_no) + " '" +
                                                 line.substr(0, 80) + "' is not key=value");
    }
    kv[Trim(line.substr(0, eq))] = Trim(line.substr(eq + 1));
  }
  return kv;
}

Result<PtzPosition> ParseVapixPosition(const std::string& body) {
  const std::string what = "ptz.cgi query=position";
  auto kv = ParseVapixKeyValues(body, what);
  if (!kv.ok()) return kv.error();
  auto pan = Number(*kv, "pan", what);
  if (!pan.ok()) return pan.error();
  auto tilt = Number(*kv, "tilt", what);
  if (!tilt.ok()) return tilt.error();
  auto zoom = Number(*kv, "zoom", what);
  if (!zoom.ok()) return zoom.error();
  // A reading no camera can give is not believed (VAPIX: pan -180..180, tilt within
  // +-180, zoom 1..9999; the margins allow other models, not absurd values).
  if (std::abs(*pan) > 360 || std::abs(*tilt) > 180 || *zoom < 0 || *zoom > 99999) {
    return MakeError(ErrorCode::kProtocol, what + ": pan=" + kv->at("pan") + " tilt=" + kv->at("tilt") + " zoom=" +
                                               kv->at("zoom") +
                                               " is no camera position (expected |pan| <= 360, |tilt| <= 180 deg, "
                                               "zoom 0..99999)");
  }
  return PtzPosition{DegToRad(*pan), DegToRad(*tilt), *zoom};
}

Result<PtzLimits> ParseVapixLimits(const std::string& body, const PtzLimits& defaults) {
  const std::string what = "ptz.cgi query=limits";
  auto kv = ParseVapixKeyValues(body, what);
  if (!kv.ok()) return kv.error();
  PtzLimits limits = defaults;
  double values[6];
  const char* keys[6] = {"MinPan", "MaxPan", "MinTilt", "MaxTilt", "MinZoom", "MaxZoom"};
  for (int i = 0; i < 6; ++i) {
    auto v = Number(*kv, keys[i], what);
    if (!v.ok()) return v.error();
    values[i] = *v;
  }
  if (values[0] >= values[1] || values[2] >= values[3] || values[4] > values[5]) {
    return MakeError(ErrorCode::kProtocol, what + ": limits are not ordered (MinPan < MaxPan, MinTilt < MaxTilt, "
                                                  "MinZoom <= MaxZoom)");
  }
  limits.min_pan = DegToRad(values[0]);
  limits.max_pan = DegToRad(values[1]);
  limits.endless_pan = values[1] - values[0] >= 359.9;
  limits.min_tilt = DegToRad(values[2]);
  limits.max_tilt = DegToRad(values[3]);
  limits.min_zoom = values[4];
  limits.max_zoom = values[5];
  return limits;
}

}  // namespace plantshadow
