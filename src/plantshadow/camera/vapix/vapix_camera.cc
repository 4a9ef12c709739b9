#include "plantshadow/camera/vapix/vapix_camera.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "plantshadow/camera/vapix/vapix_protocol.h"
#include "plantshadow/core/log.h"
#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

double WrapDeg(double d) {
  d = std::fmod(d + 180.0, 360.0);
  if (d < 0) d += 360.0;
  return d - 180.0;
}

bool Same(const PtzPosition& a, const PtzPosition& b) {
  return std::abs(a.pan - b.pan) < 1e-6 && std::abs(a.tilt - b.tilt) < 1e-6 && std::abs(a.zoom - b.zoom) < 1e-6;
}

std::string HostPort(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

}  // namespace

Status VapixOptions::Check() const {
  PS_RETURN_IF_ERROR(http.Check());
  if (!(poll_interval_s > 0) || !(position_tolerance_deg > 0) || stall_polls < 2 || !(settle_delay_s >= 0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "VapixOptions: poll_interval_s > 0, position_tolerance_deg > 0, stall_polls >= 2 and "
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
  if (reader_) reader_->Start();
  return Status::Ok();
}

Status VapixCamera::MoveAbsolute(const PtzPosition& target, double speed) {
  PS_CHECK(speed > 0 && speed <= 1, "speed must be in (0, 1]");
  if (!std::isfinite(target.pan) || !std::isfinite(target.tilt) || !std::isfinite(target.zoom)) {
    return MakeError(ErrorCode::kInvalidArgument, "camera " + name_ + ": move target is not finite");
  }
  auto reply = http_.Get("ptz.cgi move", VapixMovePath(target, speed));
  if (!reply.ok()) return reply.error();
  PS_RETURN_IF_ERROR(CheckVapixErrorBody(reply->body, "camera " + name_ + ": ptz.cgi move"));
  target_ = target;
  rest_position_.reset();
  return Status::Ok();
}

Status VapixCamera::WaitUntilIdle(double timeout_s) {
  const double start = clock_.Now();
  std::optional<PtzPosition> previous;
  double previous_time = 0;  // when the previous reading's reply arrived
  int unchanged = 0;
  std::string last = "no reading";
  for (;;) {
    auto position = GetPosition();
    const double now = clock_.Now();
    if (!position.ok()) return position.error().WithContext("waiting for the camera to stop");
    const PtzPosition& p = *position;
    char buf[128];
    std::snprintf(buf, sizeof(buf), "pan=%.4f tilt=%.4f zoom=%.0f", RadToDeg(p.pan), RadToDeg(p.tilt), p.zoom);
    last = buf;
    if (previous && Same(*previous, p)) {
      ++unchanged;
      bool at_target = false;
      if (target_) {
        const double tol = options_.position_tolerance_deg;
        at_target = std::abs(WrapDeg(RadToDeg(p.pan - target_->pan))) <= tol &&
                    std::abs(RadToDeg(p.tilt - target_->tilt)) <= tol &&
                    std::abs(p.zoom - std::clamp(std::round(target_->zoom), 1.0, 9999.0)) <= 1.0;
      }
      if (at_target || !target_ || unchanged + 1 >= options_.stall_polls) {
        if (!at_target && target_) {
          LogWarning("camera " + name_ + ": stopped at " + last + " short of the target");
        }
        rest_position_ = p;
        // At rest since the first of the agreeing readings (the camera has not moved since).
        rest_time_ = (at_target ? previous_time : now) + options_.settle_delay_s;
        if (options_.settle_delay_s > 0) clock_.SleepFor(options_.settle_delay_s);
        return Status::Ok();
      }
    } else {
      unchanged = 0;
    }
    previous = p;
    previous_time = now;
    if (now - start > timeout_s) {
      return MakeError(ErrorCode::kTimeout, "camera " + name_ + ": waiting for the camera to stop: still moving after " +
                                                std::to_string(timeout_s) + " s; last reply: " + last);
    }
    clock_.SleepFor(options_.poll_interval_s);
  }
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

Result<Frame> VapixCamera::Decode(const std::string& jpeg, const std::string& step) {
  const cv::Mat bytes(1, static_cast<int>(jpeg.size()), CV_8UC1, const_cast<char*>(jpeg.data()));
  cv::Mat image = cv::imdecode(bytes, options_.decode_grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (image.empty()) {
    return MakeError(ErrorCode::kProtocol, "camera " + name_ + ": " + step + ": the " +
                                               std::to_string(jpeg.size()) + " bytes are not a JPEG image");
  }
  Frame frame;
  frame.image = image;
  return frame;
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
  auto frame = Decode(reply->body, "jpg/image.cgi snapshot");
  if (!frame.ok()) return frame.error();
  frame->timestamp = requested;
  frame->position = position;
  ++snapshot_frames_;
  return frame;
}

}  // namespace plantshadow
