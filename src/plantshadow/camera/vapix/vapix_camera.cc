#include "plantshadow/camera/vapix/vapix_camera.h"

#include <algorithm>
#include <cmath>

#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/camera/jpeg_image.h"
#include "plantshadow/camera/ptz_position.h"
#include "plantshadow/camera/rest_wait.h"
#include "plantshadow/camera/vapix/vapix_protocol.h"

namespace plantshadow {

Status VapixOptions::Check() const {
  PS_RETURN_IF_ERROR(http.Check());
  if (!(motion_start_timeout_s >= 0) || !(poll_interval_s > 0) || !(position_tolerance_deg > 0) || stall_polls < 2 || !(settle_delay_s >= 0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "VapixOptions: motion_start_timeout_s >= 0, poll_interval_s > 0, position_tolerance_deg > 0, stall_polls >= 2 and "
                     "settle_delay_s >= 0 are required");
  }
  return Status::Ok();
}

VapixCamera::VapixCamera(std::string host, int port, std::string user, std::string password, VapixOptions options)
    : name_("vapix://" + user + "@" + HostPort(host, port)),
      options_(options),
      http_(name_, "http://" + HostPort(host, port), user, password, options.http) {
  PS_CHECK(options_.Check().ok(), "invalid VapixOptions");
  if (options_.use_stream) {
    std::string url = http_.base_url() + "/axis-cgi/mjpg/video.cgi";
    if (!options_.stream_resolution.empty()) url += "?resolution=" + options_.stream_resolution;
    reader_ = std::make_unique<MjpegReader>(url, user, password, clock_);
  }
}

VapixCamera::~VapixCamera() {
  if (reader_) reader_->Stop();
}

Status VapixCamera::Connect() {
  auto limits = GetLimits();
  if (!limits.ok()) return limits.error();
  auto position = GetPosition();
  if (!position.ok()) return position.error();
  last_position_ = *position;
  if (reader_) reader_->Start();
  return Status::Ok();
}

Status VapixCamera::MoveAbsolute(const PtzPosition& target, double speed) {
  PS_CHECK(speed > 0 && speed <= 1, "speed must be in (0, 1]");
  if (!std::isfinite(target.pan) || !std::isfinite(target.tilt) || !std::isfinite(target.zoom)) {
    return MakeError(ErrorCode::kInvalidArgument, "camera " + name_ + ": move target is not finite");
  }
  // A move not yet seen at rest (an approach pre-move) is completed first: the
  // camera's newest command wins, so the next one would cut it short.
  if (target_ && !rest_position_) PS_RETURN_IF_ERROR(WaitForRest(kPreMoveTimeoutS, false));
  auto reply = http_.Get("ptz.cgi move", VapixMovePath(target, speed));
  if (!reply.ok()) return reply.error();
  PS_RETURN_IF_ERROR(CheckVapixErrorBody(reply->body, "camera " + name_ + ": ptz.cgi move"));
  target_ = target;
  rest_position_.reset();
  return Status::Ok();
}

Status VapixCamera::WaitUntilIdle(double timeout_s) { return WaitForRest(timeout_s, true); }

Status VapixCamera::WaitForRest(double timeout_s, bool settle) {
  const RestRule rule = RestRuleFrom(options_, settle);
  // The camera reaches the target's zoom as a whole step within 1..9999 (VapixMovePath).
  std::optional<PtzPosition> reachable = target_;
  if (reachable) reachable->zoom = std::clamp(std::round(reachable->zoom), 1.0, 9999.0);
  // VAPIX has no move state: rest is seen in the position readings alone.
  auto read = [this]() -> Result<RestReading> {
    auto p = GetPosition();
    if (!p.ok()) return p.error();
    return RestReading{*p, MoveState::kUnknown, FormatPosition(*p)};
  };
  const std::optional<PtzPosition> from = target_ ? std::optional<PtzPosition>(last_position_) : std::nullopt;
  auto rest = WaitUntilAtRest(clock_, read, reachable, rule, timeout_s,
                              "camera " + name_ + ": waiting for the camera to stop", from);
  if (!rest.ok()) return rest.error();
  rest_position_ = rest->position;
  last_position_ = rest->position;
  rest_time_ = rest->since;
  if (rest->motion_seen_after_s >= 0) last_motion_start_s_ = rest->motion_seen_after_s;
  return Status::Ok();
}

Result<PtzPosition> VapixCamera::GetPosition() {
  auto reply = http_.Get("ptz.cgi query=position", "/axis-cgi/com/ptz.cgi?query=position");
  if (!reply.ok()) return reply.error();
  auto p = ParseVapixPosition(reply->body);
  if (!p.ok()) return p.error().WithContext("camera " + name_);
  return p;
}

Result<PtzLimits> VapixCamera::GetLimits() {
  auto reply = http_.Get("ptz.cgi query=limits", "/axis-cgi/com/ptz.cgi?query=limits");
  if (!reply.ok()) return reply.error();
  auto limits = ParseVapixLimits(reply->body, options_.limit_defaults);
  if (!limits.ok()) return limits.error().WithContext("camera " + name_);
  return limits;
}

std::optional<MjpegFrameBytes> VapixCamera::NewestStreamFrame() const {
  if (!reader_) return std::nullopt;
  return reader_->Newest();
}

Result<Frame> VapixCamera::GrabFrame() {
  PtzPosition position;
  if (rest_position_) {
    position = *rest_position_;
  } else {
    auto p = GetPosition();
    if (!p.ok()) return p.error();
    position = *p;
    rest_time_ = clock_.Now();
  }
  // The request leaves after t_rest: the camera cannot answer it with an image
  // taken before it was seen at rest (GrabFrame contract).
  if (const double early = rest_time_ - clock_.Now(); early > 0) clock_.SleepFor(early);
  const double requested = clock_.Now();
  auto reply = http_.Get("jpg/image.cgi snapshot", "/axis-cgi/jpg/image.cgi");
  if (!reply.ok()) return reply.error();
  PS_RETURN_IF_ERROR(CheckVapixErrorBody(reply->body, "camera " + name_ + ": jpg/image.cgi snapshot"));
  auto image = DecodeJpegImage(reply->body, options_.decode_grey, "camera " + name_ + ": jpg/image.cgi snapshot");
  if (!image.ok()) return image.error();
  Frame frame;
  frame.image = *image;
  frame.timestamp = requested;
  frame.position = position;
  ++snapshot_frames_;
  return frame;
}

}  // namespace plantshadow
