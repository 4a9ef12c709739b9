// OnvifCamera: the PtzCamera driver for ONVIF Profile S PTZ cameras.
//
// Contract (beyond ptz_camera.h):
// - Connect(): GetSystemDateAndTime (PRE_AUTH, ONVIF Core 5.9.4: the offset
//   camera_utc - local_utc goes into every WS-UsernameToken's Created), GetServices
//   (service addresses and the device's Security capabilities; GetCapabilities if it
//   fails or names no PTZ service), Media GetProfiles (the first profile with a PTZ
//   configuration, or `profile_token`; its default pan/tilt space), PTZ
//   GetConfigurationOptions (the absolute spaces and their ranges; GetNodes if it
//   lists none), Media GetSnapshotUri, and one GetStatus (where the camera is).
// - Credentials, one level per request (ONVIF Core 5.12): none for the PRE_AUTH
//   calls (GetSystemDateAndTime, GetServices, GetCapabilities; sent again with
//   credentials if the camera wants them), else a WS-UsernameToken PasswordDigest
//   (ws_security.h) unless GetServices says UsernameToken="false" or the camera
//   answers HTTP 401, then HTTP Digest (camera/http/http_digest.h). Every request
//   is sent with its body, HTTP Digest included: no body-less probe.
// - A SOAP fault is the camera's answer in any HTTP status: a typed error after one
//   attempt (kAuth for ter:NotAuthorized, else kCamera), naming the code, every
//   subcode, the reason and the HTTP status. XML text is trimmed (xs:anyURI etc.).
// - Positions: when the camera offers SphericalPositionSpaceDegrees, pan and tilt
//   are sent in degrees (ONVIF tilt sign = ours: 0 horizon, negative down);
//   otherwise PositionGenericSpace x, y in [-1, 1] mapped linearly onto the
//   camera's own range: the XRange/YRange of its SphericalPositionSpaceDegrees when
//   it lists one (a camera may tilt -90..+20), else OnvifOptions::limits. Pan is
//   wrapped into the space's -180..180. A reading without a space attribute is in
//   the profile's default space; one without Zoom (pan-tilt only) keeps the
//   commanded zoom.
//   Zoom: PositionGenericSpace [0, 1] (or the offered XRange) linearly onto
//   [limits.min_zoom, limits.max_zoom] steps. Speed: GenericSpeedSpace x = y = f.
// - MoveAbsolute(): moves are non-blocking and the newest command wins (PTZ spec):
//   a move not yet seen at rest (the scans' approach pre-move) is waited for, without
//   settle delay, before the next command is sent.
// - WaitUntilIdle(): GetStatus every poll_interval_s (camera/rest_wait.h): first
//   until the move has begun (MOVING or a changed position, at most
//   motion_start_timeout_s), then until at rest: IDLE at the target, or two agreeing
//   readings at the target when MoveStatus is UNKNOWN or absent, or stall_polls
//   unchanged readings (a clamped target; logged).
//   IDLE away from the target is not enough: cameras answer IDLE before a
//   just-commanded move has begun. Then
//   settle_delay_s; GrabFrame(): an HTTP snapshot from the snapshot URI requested
//   after that (so never of the camera before or during the move).
// - Describe(): "onvif://USER@HOST:PORT/PATH".
#pragma once

#include <optional>
#include <string>

#include "plantshadow/camera/onvif/onvif_soap.h"
#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/camera/http/http_client.h"

namespace plantshadow {

struct OnvifOptions {
  HttpOptions http;
  double motion_start_timeout_s = 2.0;  // longest wait for a commanded move to begin (rest_wait.h)
  double poll_interval_s = 0.05;
  double settle_delay_s = 0.15;
  double position_tolerance_deg = 0.02;
  int stall_polls = 10;
  bool prefer_spherical_degrees = true;
  bool use_ws_security = true;  // WS-UsernameToken unless the device says it takes none; false: HTTP Digest
  std::string profile_token;  // empty: the first profile with PTZ
  bool decode_grey = true;
  PtzLimits limits;           // for the generic space and GetLimits()
  Status Check() const;
};

class OnvifCamera final : public PtzCamera {
 public:
  OnvifCamera(std::string host, int port, std::string path, std::string user, std::string password,
              OnvifOptions options = {});

  Status Connect();

  Status MoveAbsolute(const PtzPosition& target, double speed) override;
  Status WaitUntilIdle(double timeout_s) override;
  Result<PtzPosition> GetPosition() override;
  Result<PtzLimits> GetLimits() override;
  Result<Frame> GrabFrame() override;
  Clock& clock() override { return clock_; }
  std::string Describe() const override { return name_; }

  bool uses_spherical_degrees() const { return spherical_; }
  double clock_offset_s() const { return clock_offset_s_; }
  const std::string& profile_token() const { return profile_token_; }
  bool uses_ws_security() const { return ws_security_; }
  // Seconds from the last move's command to its first visible motion (-1: none seen).
  double last_motion_start_s() const { return last_motion_start_s_; }

 private:
  Result<HttpResponse> Send(const std::string& step, const std::string& url, const std::string& body_xml,
                            bool pre_auth);
  Result<std::shared_ptr<pugi::xml_document>> Call(const std::string& step, const std::string& url,
                                                   const std::string& body_xml, bool pre_auth = false);
  std::string AbsoluteMoveBody(const PtzPosition& target, double speed) const;
  Status WaitForRest(double timeout_s, bool settle);
  Status FindServicesFromCapabilities();
  Result<OnvifPtzOptions> ReadNodeSpaces();
  static constexpr double kPreMoveTimeoutS = 60.0;
  Result<PtzPosition> StatusToPosition(const OnvifStatus& status) const;
  Result<OnvifStatus> QueryStatus();
  // Connect()'s steps, in order.
  Status ReadClockOffset();
  Status FindServices();
  Result<std::string> ChooseProfile();
  Status ReadSpaces(const std::string& ptz_config);
  Status ReadSnapshotUri();
  std::string name_;
  std::string device_url_;
  OnvifOptions options_;
  WallClock clock_;
  HttpClient http_;
  bool ws_security_ = true;  // else HTTP Digest (one credential level per request)
  double clock_offset_s_ = 0;
  std::string media_url_;
  std::string ptz_url_;
  std::string profile_token_;
  std::string snapshot_uri_;
  bool spherical_ = false;
  std::string default_space_;     // the profile's DefaultAbsolutePantTiltPositionSpace
  PtzLimits generic_limits_;      // what the generic space [-1, 1] spans (the spherical space's range)
  PtzPosition last_position_;     // the last reading at rest (or at Connect)
  double last_motion_start_s_ = -1;
  OnvifRange zoom_range_{0, 1};
  bool connected_ = false;
  std::optional<PtzPosition> target_;
  std::optional<PtzPosition> rest_position_;
};

}  // namespace plantshadow
