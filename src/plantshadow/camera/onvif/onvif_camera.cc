#include "plantshadow/camera/onvif/onvif_camera.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/camera/jpeg_image.h"
#include "plantshadow/camera/onvif/ws_security.h"
#include "plantshadow/camera/ptz_position.h"
#include "plantshadow/camera/rest_wait.h"
#include "plantshadow/core/log.h"

namespace plantshadow {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  return buf;
}

// Linear map of v from [a0, a1] onto [b0, b1].
double MapRange(double v, double a0, double a1, double b0, double b1) {
  if (a1 == a0) return b0;
  return b0 + (v - a0) * (b1 - b0) / (a1 - a0);
}

}  // namespace

Status OnvifOptions::Check() const {
  PS_RETURN_IF_ERROR(http.Check());
  if (!(motion_start_timeout_s >= 0) || !(poll_interval_s > 0) || !(settle_delay_s >= 0) || !(position_tolerance_deg > 0) || stall_polls < 2 ||
      !(limits.max_pan > limits.min_pan) || !(limits.max_tilt > limits.min_tilt) ||
      !(limits.max_zoom >= limits.min_zoom)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "OnvifOptions: motion_start_timeout_s >= 0, poll_interval_s > 0, settle_delay_s >= 0, position_tolerance_deg > 0, "
                     "stall_polls >= 2 and ordered limits are required");
  }
  return Status::Ok();
}

OnvifCamera::OnvifCamera(std::string host, int port, std::string path, std::string user, std::string password,
                         OnvifOptions options)
    : name_("onvif://" + user + "@" + HostPort(host, port) + path),
      device_url_("http://" + HostPort(host, port) + path),
      options_(options),
      http_(name_, "http://" + HostPort(host, port), user, password, options.http),
      ws_security_(options.use_ws_security) {
  PS_CHECK(options_.Check().ok(), "invalid OnvifOptions");
  PS_CHECK(!path.empty() && path[0] == '/', "ONVIF path must start with '/'");
}

// One request with one credential level: none for a PRE_AUTH call (ONVIF Core
// 5.12.2.2), else WS-UsernameToken or HTTP Digest (never both: Core 5.12.1).
Result<HttpResponse> OnvifCamera::Send(const std::string& step, const std::string& url, const std::string& body_xml,
                                       bool pre_auth) {
  const bool token = !pre_auth && ws_security_ && !http_.user().empty();
  const std::string header = token ? WsSecurityHeader(http_.user(), http_.password(), UnixNow() + clock_offset_s_) : "";
  const auto auth = !pre_auth && !ws_security_ ? HttpClient::HttpAuth::kDigest : HttpClient::HttpAuth::kNone;
  return http_.PostSoap(step, url, SoapEnvelope(header, body_xml), "application/soap+xml; charset=utf-8", auth);
}

Result<std::shared_ptr<pugi::xml_document>> OnvifCamera::Call(const std::string& step, const std::string& url,
                                                              const std::string& body_xml, bool pre_auth) {
  auto reply = Send(step, url, body_xml, pre_auth);
  if (!reply.ok()) return reply.error();
  const bool has_user = !http_.user().empty();
  if (reply->status == 401 && pre_auth && has_user) {
    reply = Send(step, url, body_xml, false);  // a camera stricter than Core about PRE_AUTH
    if (!reply.ok()) return reply.error();
  }
  if (reply->status == 401 && ws_security_ && has_user) {
    // HTTP Digest wanted: for the rest of the session, instead of the token.
    LogInfo("camera " + name_ + ": " + step + ": HTTP 401 to a WS-UsernameToken request; using HTTP Digest");
    ws_security_ = false;
    reply = Send(step, url, body_xml, false);
    if (!reply.ok()) return reply.error();
  }
  const std::string where = "camera " + name_ + ": " + step;
  if (reply->status == 401) {
    return MakeError(ErrorCode::kAuth, where + ": authentication failed for user '" + http_.user() +
                                           "' (HTTP 401; check the password in " + kCameraPasswordEnv +
                                           " or the credentials file)");
  }
  auto doc = ParseSoapReply(reply->body, where);
  if (!doc.ok()) {
    Error e = doc.error();
    if (e.code == ErrorCode::kAuth && pre_auth) return Call(step, url, body_xml, false);  // a camera stricter than Core
    e.message += " (HTTP " + std::to_string(reply->status) + ")";
    if (e.code == ErrorCode::kAuth) {
      e.message += std::string("; check the password in ") + kCameraPasswordEnv +
                   " or the credentials file, and the user '" + http_.user() + "'";
    }
    return e;
  }
  if (reply->status >= 400) {
    return MakeError(ErrorCode::kCamera, where + ": " + DescribeReply(reply->status, reply->body));
  }
  return doc;
}

// Step 1: the clock offset (unauthenticated by the ONVIF Core spec).
Status OnvifCamera::ReadClockOffset() {
  const double before = UnixNow();
  auto doc = Call("GetSystemDateAndTime", device_url_, "<tds:GetSystemDateAndTime/>", true);
  if (!doc.ok()) return doc.error();
  const double after = UnixNow();
  const pugi::xml_node utc = Descendant(SoapBody(**doc), "UTCDateTime");
  if (!utc) return Status::Ok();
  const pugi::xml_node date = Child(utc, "Date");
  const pugi::xml_node time = Child(utc, "Time");
  auto field = [](pugi::xml_node parent, const char* name) { return std::atoi(XmlText(Child(parent, name)).c_str()); };
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02dZ", field(date, "Year"), field(date, "Month"),
                field(date, "Day"), field(time, "Hour"), field(time, "Minute"), field(time, "Second"));
  auto camera_utc = ParseXsdDateTimeUtc(buf);
  if (!camera_utc.ok()) {
    return camera_utc.error().WithContext("camera " + name_ + ": GetSystemDateAndTime UTCDateTime");
  }
  // Whole seconds on the camera: an offset under 1 s is noise, not skew.
  const double offset = *camera_utc - 0.5 * (before + after);
  clock_offset_s_ = std::abs(offset) < 1.0 ? 0.0 : offset;
  return Status::Ok();
}

// Step 2: the Media and PTZ service addresses, and which credentials the device
// takes: GetServices (Core 8.1.2.1) first, GetCapabilities (legacy) as the fallback.
Status OnvifCamera::FindServices() {
  media_url_ = device_url_;
  ptz_url_ = device_url_;
  auto doc = Call("GetServices", device_url_,
                  "<tds:GetServices><tds:IncludeCapability>true</tds:IncludeCapability></tds:GetServices>", true);
  if (doc.ok()) {
    const OnvifServices services = ParseServices(**doc);
    // WS-UsernameToken unless the device says it takes none (Profile S requires it).
    if (services.username_token == false) ws_security_ = false;
    if (!services.media.empty()) media_url_ = services.media;
    if (!services.ptz.empty()) {
      ptz_url_ = services.ptz;
      return Status::Ok();
    }
  } else if (doc.error().code == ErrorCode::kAuth || doc.error().code == ErrorCode::kTimeout) {
    return doc.error();
  }
  return FindServicesFromCapabilities();
}

Status OnvifCamera::FindServicesFromCapabilities() {
  auto doc = Call("GetCapabilities", device_url_,
                  "<tds:GetCapabilities><tds:Category>All</tds:Category></tds:GetCapabilities>", true);
  if (!doc.ok()) return doc.error();
  const pugi::xml_node caps = Descendant(SoapBody(**doc), "Capabilities");
  const std::string media = XmlText(Child(Child(caps, "Media"), "XAddr"));
  const std::string ptz = XmlText(Child(Child(caps, "PTZ"), "XAddr"));
  if (!media.empty()) media_url_ = media;
  if (ptz.empty()) {
    return MakeError(ErrorCode::kCamera,
                     "camera " + name_ + ": GetServices and GetCapabilities: the camera has no PTZ service");
  }
  ptz_url_ = ptz;
  return Status::Ok();
}

// Step 3: the media profile (the first with PTZ, or the one asked for); its PTZ configuration token.
Result<std::string> OnvifCamera::ChooseProfile() {
  auto doc = Call("GetProfiles", media_url_, "<trt:GetProfiles/>");
  if (!doc.ok()) return doc.error();
  auto profiles = ParseProfiles(**doc);
  if (!profiles.ok()) return profiles.error().WithContext("camera " + name_);
  for (const OnvifProfile& p : *profiles) {
    if (options_.profile_token.empty() ? !p.ptz_configuration_token.empty() : p.token == options_.profile_token) {
      profile_token_ = p.token;
      default_space_ = p.default_pan_tilt_space;
      if (!p.ptz_configuration_token.empty()) return p.ptz_configuration_token;
      break;
    }
  }
  return MakeError(ErrorCode::kCamera, "camera " + name_ + ": GetProfiles: no media profile " +
                                           (options_.profile_token.empty()
                                                ? "with a PTZ configuration"
                                                : "'" + options_.profile_token + "' with PTZ"));
}

// Step 4: the absolute position spaces the camera offers.
Status OnvifCamera::ReadSpaces(const std::string& ptz_config) {
  auto doc = Call("GetConfigurationOptions", ptz_url_,
                  "<tptz:GetConfigurationOptions><tptz:ConfigurationToken>" + XmlEscape(ptz_config) +
                      "</tptz:ConfigurationToken></tptz:GetConfigurationOptions>");
  if (!doc.ok()) return doc.error();
  auto options = ParsePtzConfigurationOptions(**doc);
  if (!options.ok()) return options.error().WithContext("camera " + name_);
  if (options->pan_tilt_spaces.empty()) {
    auto nodes = ReadNodeSpaces();
    if (!nodes.ok()) return nodes.error();
    options = std::move(nodes);
  }
  bool generic = false;
  spherical_ = false;
  generic_limits_ = options_.limits;
  for (const OnvifSpace& s : options->pan_tilt_spaces) {
    if (s.uri == kPanTiltSphericalDegrees) {
      spherical_ = options_.prefer_spherical_degrees;
      // The camera's own range in degrees: what its generic space [-1, 1] spans.
      if (s.x.max > s.x.min && s.y.max > s.y.min) {
        generic_limits_.min_pan = s.x.min * kDeg;
        generic_limits_.max_pan = s.x.max * kDeg;
        generic_limits_.min_tilt = s.y.min * kDeg;
        generic_limits_.max_tilt = s.y.max * kDeg;
      }
    }
    if (s.uri == kPanTiltGenericSpace) generic = true;
  }
  if (!spherical_ && !generic) {
    return MakeError(ErrorCode::kCamera, "camera " + name_ +
                                             ": GetConfigurationOptions: neither SphericalPositionSpaceDegrees nor "
                                             "PositionGenericSpace is offered for absolute pan/tilt");
  }
  for (const OnvifSpace& s : options->zoom_spaces) {
    if (s.uri == kZoomGenericSpace && s.x.max > s.x.min) zoom_range_ = s.x;
  }
  return Status::Ok();
}

// GetNodes' SupportedPTZSpaces, for a camera whose configuration options list none.
Result<OnvifPtzOptions> OnvifCamera::ReadNodeSpaces() {
  auto doc = Call("GetNodes", ptz_url_, "<tptz:GetNodes/>");
  if (!doc.ok()) return doc.error();
  pugi::xml_node spaces = Descendant(SoapBody(**doc), "SupportedPTZSpaces");
  if (!spaces) {
    return MakeError(ErrorCode::kCamera,
                     "camera " + name_ + ": neither GetConfigurationOptions nor GetNodes lists PTZ spaces");
  }
  spaces.set_name("tt:Spaces");  // the same content model (tt:PTZSpaces)
  auto options = ParsePtzConfigurationOptions(**doc);
  if (!options.ok()) return options.error().WithContext("camera " + name_ + ": GetNodes");
  return options;
}

// Step 5: where snapshots come from.
Status OnvifCamera::ReadSnapshotUri() {
  auto doc = Call("GetSnapshotUri", media_url_,
                  "<trt:GetSnapshotUri><trt:ProfileToken>" + XmlEscape(profile_token_) +
                      "</trt:ProfileToken></trt:GetSnapshotUri>");
  if (!doc.ok()) return doc.error();
  snapshot_uri_ = XmlText(Descendant(SoapBody(**doc), "Uri"));
  if (snapshot_uri_.empty()) {
    return MakeError(ErrorCode::kCamera, "camera " + name_ + ": GetSnapshotUri: the reply has no MediaUri/Uri");
  }
  return Status::Ok();
}

Status OnvifCamera::Connect() {
  PS_RETURN_IF_ERROR(ReadClockOffset());
  PS_RETURN_IF_ERROR(FindServices());
  auto ptz_config = ChooseProfile();
  if (!ptz_config.ok()) return ptz_config.error();
  PS_RETURN_IF_ERROR(ReadSpaces(*ptz_config));
  PS_RETURN_IF_ERROR(ReadSnapshotUri());
  connected_ = true;
  // Where the camera is: the first move's start is judged against it.
  auto position = GetPosition();
  if (!position.ok()) return position.error();
  last_position_ = *position;
  return Status::Ok();
}

Status OnvifCamera::MoveAbsolute(const PtzPosition& target, double speed) {
  PS_CHECK(connected_, "OnvifCamera::Connect() must succeed first");
  PS_CHECK(speed > 0 && speed <= 1, "speed must be in (0, 1]");
  if (!std::isfinite(target.pan) || !std::isfinite(target.tilt) || !std::isfinite(target.zoom)) {
    return MakeError(ErrorCode::kInvalidArgument, "camera " + name_ + ": move target is not finite");
  }
  // ONVIF moves are non-blocking and the newest command wins: a move not yet seen
  // at rest (an approach pre-move) is completed and confirmed before the next one.
  if (target_ && !rest_position_) PS_RETURN_IF_ERROR(WaitForRest(kPreMoveTimeoutS, false));
  auto doc = Call("AbsoluteMove", ptz_url_, AbsoluteMoveBody(target, speed));
  if (!doc.ok()) return doc.error();
  target_ = target;
  rest_position_.reset();
  return Status::Ok();
}

std::string OnvifCamera::AbsoluteMoveBody(const PtzPosition& target, double speed) const {
  const PtzLimits& l = options_.limits;
  double x = 0, y = 0;
  const char* space = nullptr;
  if (spherical_) {
    x = WrapDeg(target.pan / kDeg);  // the space's -180..180
    y = target.tilt / kDeg;
    space = kPanTiltSphericalDegrees;
  } else {
    const PtzLimits& g = generic_limits_;
    double pan = target.pan;
    if (g.endless_pan) pan = std::remainder(pan, 2 * std::numbers::pi);
    x = std::clamp(MapRange(pan, g.min_pan, g.max_pan, -1, 1), -1.0, 1.0);
    y = std::clamp(MapRange(target.tilt, g.min_tilt, g.max_tilt, -1, 1), -1.0, 1.0);
    space = kPanTiltGenericSpace;
  }
  const double zx = MapRange(target.zoom, l.min_zoom, l.max_zoom, zoom_range_.min, zoom_range_.max);
  return "<tptz:AbsoluteMove><tptz:ProfileToken>" + XmlEscape(profile_token_) +
         "</tptz:ProfileToken><tptz:Position><tt:PanTilt x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" space=\"" + space +
         "\"/><tt:Zoom x=\"" + Num(zx) + "\" space=\"" + kZoomGenericSpace +
         "\"/></tptz:Position><tptz:Speed><tt:PanTilt x=\"" + Num(speed) + "\" y=\"" + Num(speed) + "\" space=\"" +
         kPanTiltGenericSpeedSpace + "\"/><tt:Zoom x=\"" + Num(speed) + "\" space=\"" + kZoomGenericSpeedSpace +
         "\"/></tptz:Speed></tptz:AbsoluteMove>";
}

Result<PtzPosition> OnvifCamera::StatusToPosition(const OnvifStatus& s) const {
  const PtzLimits& l = options_.limits;
  // A reading without a space is in the profile's default space (PTZ 5.3).
  const std::string space = !s.pan_tilt_space.empty() ? s.pan_tilt_space
                            : !default_space_.empty() ? default_space_
                            : (spherical_ ? kPanTiltSphericalDegrees : kPanTiltGenericSpace);
  if (space != kPanTiltSphericalDegrees && space != kPanTiltGenericSpace) {
    return MakeError(ErrorCode::kProtocol,
                     "camera " + name_ + ": GetStatus: position in unsupported space '" + space + "'");
  }
  // A reading no camera can give is not believed (the generic space is -1..1; a
  // little slack for rounding).
  const bool degrees = space == kPanTiltSphericalDegrees;
  if (degrees ? (std::abs(s.pan_tilt_x) > 360 || std::abs(s.pan_tilt_y) > 180)
              : (std::abs(s.pan_tilt_x) > 1.01 || std::abs(s.pan_tilt_y) > 1.01)) {
    return MakeError(ErrorCode::kProtocol, "camera " + name_ + ": GetStatus: PanTilt x=" + Num(s.pan_tilt_x) +
                                               " y=" + Num(s.pan_tilt_y) + " is outside " +
                                               (degrees ? "|x| <= 360, |y| <= 180 deg" : "the generic space -1..1"));
  }
  PtzPosition p;
  if (space == kPanTiltSphericalDegrees) {
    p.pan = s.pan_tilt_x * kDeg;
    p.tilt = s.pan_tilt_y * kDeg;
  } else {
    const PtzLimits& g = generic_limits_;
    p.pan = MapRange(s.pan_tilt_x, -1, 1, g.min_pan, g.max_pan);
    p.tilt = MapRange(s.pan_tilt_y, -1, 1, g.min_tilt, g.max_tilt);
  }
  if (s.has_zoom) {
    p.zoom = MapRange(s.zoom_x, zoom_range_.min, zoom_range_.max, l.min_zoom, l.max_zoom);
  } else {
    // A pan-tilt-only reading: the zoom is the one last commanded.
    p.zoom = target_ ? std::clamp(target_->zoom, std::min(l.min_zoom, l.max_zoom), std::max(l.min_zoom, l.max_zoom))
                     : last_position_.zoom;
  }
  return p;
}

Result<OnvifStatus> OnvifCamera::QueryStatus() {
  auto doc = Call("GetStatus", ptz_url_,
                  "<tptz:GetStatus><tptz:ProfileToken>" + XmlEscape(profile_token_) +
                      "</tptz:ProfileToken></tptz:GetStatus>");
  if (!doc.ok()) return doc.error();
  auto status = ParsePtzStatus(**doc);
  if (!status.ok()) return status.error().WithContext("camera " + name_);
  return status;
}

Status OnvifCamera::WaitUntilIdle(double timeout_s) {
  PS_CHECK(connected_, "OnvifCamera::Connect() must succeed first");
  return WaitForRest(timeout_s, true);
}

Status OnvifCamera::WaitForRest(double timeout_s, bool settle) {
  const RestRule rule = RestRuleFrom(options_, settle);
  std::optional<PtzPosition> reachable = target_;
  if (reachable) {
    const double lo = std::min(options_.limits.min_zoom, options_.limits.max_zoom);
    const double hi = std::max(options_.limits.min_zoom, options_.limits.max_zoom);
    reachable->zoom = std::clamp(reachable->zoom, lo, hi);
  }
  auto read = [this]() -> Result<RestReading> {
    auto status = QueryStatus();
    if (!status.ok()) return status.error();
    auto p = StatusToPosition(*status);
    if (!p.ok()) return p.error();
    const MoveState state = status->state == OnvifMoveState::kIdle     ? MoveState::kIdle
                            : status->state == OnvifMoveState::kMoving ? MoveState::kMoving
                                                                       : MoveState::kUnknown;
    return RestReading{*p, state, status->move_status + " " + FormatPosition(*p)};
  };
  const std::optional<PtzPosition> from = target_ ? std::optional<PtzPosition>(last_position_) : std::nullopt;
  auto rest = WaitUntilAtRest(clock_, read, reachable, rule, timeout_s, "camera " + name_ + ": GetStatus", from);
  if (!rest.ok()) return rest.error();
  rest_position_ = rest->position;
  last_position_ = rest->position;
  if (rest->motion_seen_after_s >= 0) last_motion_start_s_ = rest->motion_seen_after_s;
  return Status::Ok();
}

Result<PtzPosition> OnvifCamera::GetPosition() {
  PS_CHECK(connected_, "OnvifCamera::Connect() must succeed first");
  auto status = QueryStatus();
  if (!status.ok()) return status.error();
  return StatusToPosition(*status);
}

Result<PtzLimits> OnvifCamera::GetLimits() { return options_.limits; }

Result<Frame> OnvifCamera::GrabFrame() {
  PS_CHECK(connected_, "OnvifCamera::Connect() must succeed first");
  PtzPosition position;
  if (rest_position_) {
    position = *rest_position_;
  } else {
    auto p = GetPosition();
    if (!p.ok()) return p.error();
    position = *p;
  }
  const double requested = clock_.Now();
  auto reply = http_.GetUrl("snapshot", snapshot_uri_);
  if (!reply.ok()) return reply.error();
  auto image = DecodeJpegImage(reply->body, options_.decode_grey, "camera " + name_ + ": snapshot");
  if (!image.ok()) return image.error();
  Frame frame;
  frame.image = *image;
  frame.timestamp = requested;
  frame.position = position;
  return frame;
}

}  // namespace plantshadow
