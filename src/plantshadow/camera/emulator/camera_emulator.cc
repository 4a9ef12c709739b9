#include "plantshadow/camera/emulator/camera_emulator.h"

#include <httplib.h>
#include <pugixml.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/camera/emulator/digest_auth.h"
#include "plantshadow/camera/emulator/onvif_replies.h"
#include "plantshadow/camera/onvif/onvif_soap.h"
#include "plantshadow/camera/onvif/ws_security.h"
#include "plantshadow/core/clock.h"
#include "plantshadow/core/log.h"

namespace plantshadow {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kBoundary = "plantshadowframe";

double MapRange(double v, double a0, double a1, double b0, double b1) {
  if (a1 == a0) return b0;
  return b0 + (v - a0) * (b1 - b0) / (a1 - a0);
}

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

bool ParseDouble(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

Status CameraEmulatorOptions::Check() const {
  if (port < 0 || port > 65535 || !(time_scale >= 0) || !(latency_ms >= 0) || !(stream_delay_ms >= 0) || drop_stream_after < 0 ||
      fail_every < 0 || truncate_snapshot_every < 0 || !(stream_fps > 0) || jpeg_quality < 1 || jpeg_quality > 100 || host.empty()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "camera emulator options: port 0..65535, time_scale >= 0, latency_ms >= 0, stream_delay_ms >= 0, "
                     "drop_stream_after >= 0, fail_every >= 0, truncate_snapshot_every >= 0, stream_fps > 0, jpeg_quality 1..100 and a host");
  }
  if ((behaviour.digest_algorithm != "MD5" && behaviour.digest_algorithm != "SHA-256") ||
      !(behaviour.digest_nonce_lifetime_s > 0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "camera emulator options: digest_algorithm MD5 or SHA-256 and digest_nonce_lifetime_s > 0");
  }
  if (!user.empty() && password.empty()) {
    return MakeError(ErrorCode::kAuth, std::string("camera emulator: --user needs a password in ") +
                                           kCameraPasswordEnv + " or a credentials file");
  }
  return Status::Ok();
}

Result<CameraEmulatorOptions::Protocol> ParseEmulatorProtocol(const std::string& name) {
  if (name == "vapix") return CameraEmulatorOptions::Protocol::kVapix;
  if (name == "onvif") return CameraEmulatorOptions::Protocol::kOnvif;
  return MakeError(ErrorCode::kInvalidArgument, "--protocol '" + name + "': expected vapix or onvif");
}

class CameraEmulator::Impl {
 public:
  Impl(PtzCamera& camera, const CameraEmulatorOptions& options)
      : camera_(camera),
        options_(options),
        auth_("plantshadow-emulator", options.user, options.password, options.behaviour.digest_nonce_lifetime_s,
              options.behaviour.digest_algorithm) {}

  Status Init();
  void Serve() { server_.listen_after_bind(); }
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(stream_mutex_);
      stopping_ = true;
    }
    stream_cv_.notify_all();
    server_.stop();
  }

  PtzCamera& camera_;
  CameraEmulatorOptions options_;
  DigestAuthenticator auth_;
  httplib::Server server_;
  WallClock wall_;
  int port_ = 0;
  std::thread thread_;

  std::mutex mutex_;  // camera and move state
  PtzPosition from_, to_;
  double move_start_ = 0, move_end_ = 0;
  std::string jpeg_current_, jpeg_pending_;
  long frame_generation_ = 0;  // +1 whenever jpeg_current_ changes
  bool onvif_spherical_ = false;
  PtzLimits limits_;  // the camera's range as the protocol reports it (behaviour.tilt_max_deg)

  std::mutex record_mutex_;
  std::vector<std::string> recorded_;  // SOAP requests and replies (options_.record_soap)
  static constexpr std::size_t kMaxRecorded = 200000;

  std::mutex stream_mutex_;
  std::condition_variable stream_cv_;
  bool stopping_ = false;

  std::atomic<long> requests_{0}, moves_{0}, injected_{0}, auth_rejections_{0}, frames_streamed_{0},
      stream_drops_{0}, interrupted_moves_{0}, empty_posts_{0}, double_credentials_{0}, soap_faults_{0},
      digest_challenges_{0}, stale_nonces_{0}, digest_replays_{0}, snapshots_{0};
  std::atomic<double> camera_time_{0};
  std::atomic<double> compute_s_{0};

 private:
  // State helpers (mutex_ held).
  void Advance(double now) {
    if (now >= move_end_ && !jpeg_pending_.empty()) {
      jpeg_current_ = std::move(jpeg_pending_);
      jpeg_pending_.clear();
      ++frame_generation_;
    }
  }
  PtzPosition CurrentPosition(double now) const {
    if (now < move_start_) return from_;  // the motion has not started yet
    if (now >= move_end_ || move_end_ <= move_start_) return to_;
    const double s = (now - move_start_) / (move_end_ - move_start_);
    PtzPosition p;
    p.pan = from_.pan + s * std::remainder(to_.pan - from_.pan, 2 * std::numbers::pi);
    p.pan = std::remainder(p.pan, 2 * std::numbers::pi);
    p.tilt = from_.tilt + s * (to_.tilt - from_.tilt);
    p.zoom = from_.zoom + s * (to_.zoom - from_.zoom);
    return p;
  }
  Result<std::string> Encode(const cv::Mat& image) const {
    std::vector<unsigned char> bytes;
    if (!cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality})) {
      return MakeError(ErrorCode::kInternal, "camera emulator: JPEG encoding failed");
    }
    return std::string(bytes.begin(), bytes.end());
  }

 public:
  // In motion (a camera waiting to start a move says IDLE: that is what real ones do).
  bool Moving(double now) {
    std::lock_guard<std::mutex> lock(mutex_);
    return now >= move_start_ && now < move_end_;
  }
  PtzPosition Position() {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = wall_.Now();
    Advance(now);
    return CurrentPosition(now);
  }
  std::string Jpeg() {
    std::lock_guard<std::mutex> lock(mutex_);
    Advance(wall_.Now());
    return jpeg_current_;
  }
  std::pair<std::string, long> JpegAndGeneration() {
    std::lock_guard<std::mutex> lock(mutex_);
    Advance(wall_.Now());
    return {jpeg_current_, frame_generation_};
  }
  // The current frame's generation and the wall seconds until a move's new frame
  // becomes current (+inf if none is pending).
  std::pair<long, double> FrameState() {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = wall_.Now();
    Advance(now);
    return {frame_generation_, jpeg_pending_.empty() ? std::numeric_limits<double>::infinity() : move_end_ - now};
  }
  // Lets waiting stream connections see a new move (taking the lock orders the
  // notification after any waiter's check).
  void WakeStreams() {
    { std::lock_guard<std::mutex> lock(stream_mutex_); }
    stream_cv_.notify_all();
  }
  Status Move(const PtzPosition& target, double speed);
  Result<PtzPosition> InterruptMove(double now);
  Status GrabInitialFrame();

  bool Authorised(const httplib::Request& req) {
    if (options_.user.empty()) return true;
    return auth_.Check(req.get_header_value("Authorization"), req.method, req.target, wall_.Now()) ==
           DigestAuthenticator::Outcome::kOk;
  }
  // A 401 with a fresh challenge (stale=true when the request's only fault was the
  // nonce's age). The second Check sees what the first saw: it records an nc only
  // when it accepts.
  void Challenge(const httplib::Request& req, httplib::Response& res) {
    ++auth_rejections_;
    ++digest_challenges_;
    const auto outcome =
        auth_.Check(req.get_header_value("Authorization"), req.method, req.target, wall_.Now());
    if (outcome == DigestAuthenticator::Outcome::kStale) ++stale_nonces_;
    if (outcome == DigestAuthenticator::Outcome::kReplay) ++digest_replays_;
    res.status = 401;
    res.set_header("WWW-Authenticate", auth_.Challenge(wall_.Now(), outcome == DigestAuthenticator::Outcome::kStale));
    res.set_content("Unauthorized", "text/plain");
  }

  std::string BaseUrl() const { return "http://" + options_.host + ":" + std::to_string(port_); }

  void HandlePtzCgi(const httplib::Request& req, httplib::Response& res);
  void HandleStream(const httplib::Request& req, httplib::Response& res);
  void HandleSnapshot(const httplib::Request& req, httplib::Response& res);
  void HandleSoap(const httplib::Request& req, httplib::Response& res);
  void AnswerSoap(const httplib::Request& req, httplib::Response& res);
  std::string SoapAction(const std::string& action, pugi::xml_node request, httplib::Response& res);
  std::string SoapAbsoluteMove(pugi::xml_node request, httplib::Response& res);
  std::string SoapGetStatus(pugi::xml_node request, httplib::Response& res);
  std::string SoapGetSnapshotUri(pugi::xml_node request, httplib::Response& res);
  std::string SoapGetStreamUri(pugi::xml_node request, httplib::Response& res);
  std::string SoapStop(pugi::xml_node request, httplib::Response& res);
  bool KnownProfile(pugi::xml_node request, httplib::Response& res);
  bool RefuseEmptyPost(const httplib::Request& req, httplib::Response& res);
  bool AuthoriseSoap(const httplib::Request& req, const pugi::xml_document& doc, const std::string& action,
                     httplib::Response& res);
  void SetFault(httplib::Response& res, const std::string& code, const std::vector<std::string>& subcodes,
                const std::string& reason);
  Result<PtzPosition> AbsoluteMoveTarget(pugi::xml_node position, bool* spherical);
  OnvifReplyContext ReplyContext() const;
};

Status CameraEmulator::Impl::GrabInitialFrame() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto limits = camera_.GetLimits();
  if (!limits.ok()) return limits.error();
  limits_ = *limits;
  if (options_.behaviour.tilt_max_deg) limits_.max_tilt = *options_.behaviour.tilt_max_deg * kDeg;
  auto position = camera_.GetPosition();
  if (!position.ok()) return position.error();
  from_ = to_ = *position;
  const double t0 = camera_.clock().Now();
  auto frame = camera_.GrabFrame();
  if (!frame.ok()) return frame.error();
  camera_time_ = camera_time_ + (camera_.clock().Now() - t0);
  auto jpeg = Encode(frame->image);
  if (!jpeg.ok()) return jpeg.error();
  jpeg_current_ = std::move(*jpeg);
  return Status::Ok();
}

// Where a new command finds the camera (mutex_ held): a move in progress either ends
// at once (it "arrives": the blocking emulator) or, when the newest command wins,
// stops where it is, and the virtual camera is taken there first so that it makes
// the path a real camera makes.
Result<PtzPosition> CameraEmulator::Impl::InterruptMove(double now) {
  const bool in_progress = now < move_end_;
  if (!in_progress || !options_.behaviour.newest_command_wins) {
    if (in_progress) move_start_ = move_end_ = now;
    Advance(now);
    return CurrentPosition(now);
  }
  const PtzPosition here = CurrentPosition(now);
  ++interrupted_moves_;
  jpeg_pending_.clear();  // the interrupted move's frame is never shown
  move_start_ = move_end_ = now;
  from_ = to_ = here;
  const double t0 = camera_.clock().Now();
  PS_RETURN_IF_ERROR(camera_.MoveAbsolute(here, 1.0));
  PS_RETURN_IF_ERROR(camera_.WaitUntilIdle(3600.0));
  camera_time_ = camera_time_ + (camera_.clock().Now() - t0);
  return here;
}

Status CameraEmulator::Impl::Move(const PtzPosition& target, double speed) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = wall_.Now();
  struct ComputeTimer {
    Impl* impl;
    double start;
    ~ComputeTimer() { impl->compute_s_ = impl->compute_s_ + (impl->wall_.Now() - start); }
  } timer{this, now};
  auto start = InterruptMove(now);
  if (!start.ok()) return start.error();
  const double t0 = camera_.clock().Now();
  PS_RETURN_IF_ERROR(camera_.MoveAbsolute(target, speed));
  PS_RETURN_IF_ERROR(camera_.WaitUntilIdle(3600.0));
  auto position = camera_.GetPosition();
  if (!position.ok()) return position.error();
  auto frame = camera_.GrabFrame();
  if (!frame.ok()) return frame.error();
  const double dt = camera_.clock().Now() - t0;
  camera_time_ = camera_time_ + dt;
  ++moves_;
  auto jpeg = Encode(frame->image);
  if (!jpeg.ok()) return jpeg.error();
  from_ = *start;
  to_ = *position;
  // The reply leaves now; the motion begins motion_start_delay_s (camera time) later.
  move_start_ = wall_.Now() + options_.behaviour.motion_start_delay_s * options_.time_scale;
  move_end_ = move_start_ + dt * options_.time_scale;
  jpeg_pending_ = std::move(*jpeg);
  Advance(now);
  return Status::Ok();
}

void CameraEmulator::Impl::HandlePtzCgi(const httplib::Request& req, httplib::Response& res) {
  if (req.has_param("query")) {
    const std::string q = req.get_param_value("query");
    if (q == "position") {
      const PtzPosition p = Position();
      res.set_content("pan=" + Fmt("%.4f", p.pan / kDeg) + "\ntilt=" + Fmt("%.4f", p.tilt / kDeg) +
                          "\nzoom=" + Fmt("%.0f", p.zoom) + "\niris=5000\nfocus=5000\nautofocus=on\n",
                      "text/plain");
    } else if (q == "limits") {
      const PtzLimits& l = limits_;
      res.set_content("MinPan=" + Fmt("%.2f", l.min_pan / kDeg) + "\nMaxPan=" + Fmt("%.2f", l.max_pan / kDeg) +
                          "\nMinTilt=" + Fmt("%.2f", l.min_tilt / kDeg) + "\nMaxTilt=" +
                          Fmt("%.2f", l.max_tilt / kDeg) + "\nMinZoom=" + Fmt("%.0f", l.min_zoom) +
                          "\nMaxZoom=" + Fmt("%.0f", l.max_zoom) + "\nMinIris=1\nMaxIris=9999\n",
                      "text/plain");
    } else {
      res.set_content("Error: query=" + q + " is not supported (position, limits)\n", "text/plain");
    }
    return;
  }
  PtzPosition target = Position();
  double speed_steps = 100;
  struct Field {
    const char* name;
    double* value;
    double scale;
  } fields[] = {{"pan", &target.pan, kDeg}, {"tilt", &target.tilt, kDeg}, {"zoom", &target.zoom, 1.0},
                {"speed", &speed_steps, 1.0}};
  bool any = false;
  for (const Field& f : fields) {
    if (!req.has_param(f.name)) continue;
    double v = 0;
    if (!ParseDouble(req.get_param_value(f.name), &v)) {
      res.set_content(std::string("Error: ") + f.name + "=" + req.get_param_value(f.name) + " is not a number\n",
                      "text/plain");
      return;
    }
    *f.value = v * f.scale;
    if (std::string(f.name) != "speed") any = true;
  }
  if (!any) {
    res.set_content("Error: no pan, tilt, zoom or query parameter\n", "text/plain");
    return;
  }
  if (options_.behaviour.vapix_pan_range_checked && req.has_param("pan") &&
      (target.pan < -std::numbers::pi - 1e-9 || target.pan > std::numbers::pi + 1e-9)) {
    res.set_content("Error: pan=" + req.get_param_value("pan") + " outside -180..180\n", "text/plain");
    return;
  }
  if (speed_steps < 1 || speed_steps > 100) {
    res.set_content("Error: speed=" + Fmt("%g", speed_steps) + " outside 1..100\n", "text/plain");
    return;
  }
  const Status moved = Move(target, speed_steps / 100.0);
  WakeStreams();
  if (!moved.ok()) {
    res.set_content("Error: " + moved.error().message + "\n", "text/plain");
    return;
  }
  res.status = 204;
}

void CameraEmulator::Impl::HandleSnapshot(const httplib::Request&, httplib::Response& res) {
  std::string jpeg = Jpeg();
  // A fault: the JPEG cut in half (a camera's encoder or a proxy that gave up).
  const int every = options_.truncate_snapshot_every;
  if (every > 0 && ++snapshots_ % every == 0) jpeg.resize(jpeg.size() / 2);
  res.set_content(jpeg, "image/jpeg");
}

void CameraEmulator::Impl::HandleStream(const httplib::Request&, httplib::Response& res) {
  auto frames = std::make_shared<int>(0);
  auto sent_generation = std::make_shared<long>(-1);
  const double period = 1.0 / options_.stream_fps;
  res.set_chunked_content_provider(
      std::string("multipart/x-mixed-replace; boundary=") + kBoundary,
      [this, frames, sent_generation, period](std::size_t, httplib::DataSink& sink) {
        {
          std::unique_lock<std::mutex> lock(stream_mutex_);
          if (*frames > 0) {
            // One frame period; with push_frame_at_rest, at once when a move's new frame is current.
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(period);
            while (!stopping_) {
              const auto now = std::chrono::steady_clock::now();
              if (now >= deadline) break;
              std::chrono::duration<double> wait = deadline - now;
              if (options_.push_frame_at_rest) {
                const auto [generation, due_s] = FrameState();
                if (generation != *sent_generation) break;
                if (due_s < wait.count()) wait = std::chrono::duration<double>(std::max(0.0, due_s));
              }
              stream_cv_.wait_for(lock, wait);
            }
          }
          if (stopping_) return false;
        }
        if (options_.drop_stream_after > 0 && *frames >= options_.drop_stream_after) {
          ++stream_drops_;
          return false;  // drops the connection without the closing chunk
        }
        const auto [jpeg, generation] = JpegAndGeneration();
        *sent_generation = generation;
        if (options_.stream_delay_ms > 0) {
          // The frame was taken now; it leaves the camera stream_delay_ms later.
          std::unique_lock<std::mutex> lock(stream_mutex_);
          stream_cv_.wait_for(lock, std::chrono::duration<double, std::milli>(options_.stream_delay_ms),
                              [this] { return stopping_; });
          if (stopping_) return false;
        }
        const std::string head = std::string("--") + kBoundary + "\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                                 std::to_string(jpeg.size()) + "\r\n\r\n";
        if (!sink.write(head.data(), head.size()) || !sink.write(jpeg.data(), jpeg.size()) ||
            !sink.write("\r\n", 2)) {
          return false;
        }
        ++*frames;
        ++frames_streamed_;
        return true;
      });
}

namespace {

// Checks a WS-UsernameToken: 1 valid, 0 absent, -1 present but wrong.
int CheckUsernameToken(pugi::xml_node envelope, const std::string& user, const std::string& password) {
  const pugi::xml_node token = Descendant(Child(Child(envelope, "Header"), "Security"), "UsernameToken");
  if (!token) return 0;
  const std::string name = Child(token, "Username").text().as_string();
  const pugi::xml_node pw = Child(token, "Password");
  const std::string created = Child(token, "Created").text().as_string();
  auto nonce = Base64Decode(Child(token, "Nonce").text().as_string());
  if (name != user || !nonce.ok()) return -1;
  const std::string type = pw.attribute("Type").as_string();
  const std::string given = pw.text().as_string();
  if (type.find("#PasswordText") != std::string::npos) return given == password ? 1 : -1;
  return WsPasswordDigest(*nonce, created, password) == given ? 1 : -1;
}

// The first element child of the SOAP Body, or null.
pugi::xml_node SoapRequestElement(const pugi::xml_document& doc) {
  for (pugi::xml_node c = Child(Child(doc, "Envelope"), "Body").first_child(); c; c = c.next_sibling()) {
    if (c.type() == pugi::node_element) return c;
  }
  return {};
}

// ONVIF Core 5.12.2.2: the calls of access class PRE_AUTH need no credentials.
bool IsPreAuth(const std::string& action) {
  static const char* const kPreAuth[] = {"GetSystemDateAndTime", "GetServices", "GetCapabilities",
                                         "GetServiceCapabilities", "GetWsdlUrl", "GetHostname",
                                         "GetEndpointReference"};
  for (const char* a : kPreAuth) {
    if (action == a) return true;
  }
  return false;
}

std::string TrimmedText(pugi::xml_node node) {
  std::string t = node.text().as_string();
  const auto first = t.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return t.substr(first, t.find_last_not_of(" \t\r\n") - first + 1);
}

}  // namespace

void CameraEmulator::Impl::SetFault(httplib::Response& res, const std::string& code,
                                    const std::vector<std::string>& subcodes, const std::string& reason) {
  ++soap_faults_;
  res.status = options_.behaviour.fault_http_status;
  res.set_content(OnvifFault(code, subcodes, reason), "application/soap+xml; charset=utf-8");
}

// libcurl probes a Digest server with a body-less POST: the blocking emulator
// answers it with a challenge; real cameras answer it with a fault (400 or 500).
bool CameraEmulator::Impl::RefuseEmptyPost(const httplib::Request& req, httplib::Response& res) {
  if (!req.body.empty()) return false;
  ++empty_posts_;
  if (options_.behaviour.empty_post_status == 401) {
    if (options_.user.empty() || Authorised(req)) return false;
    Challenge(req, res);
    return true;
  }
  ++soap_faults_;
  res.status = options_.behaviour.empty_post_status;
  res.set_content(OnvifFault("env:Sender", {"ter:WellFormed"}, "No SOAP message in the request body"),
                  "application/soap+xml; charset=utf-8");
  return true;
}

// True when the request may go on; otherwise the answer is set (a fault or a challenge).
bool CameraEmulator::Impl::AuthoriseSoap(const httplib::Request& req, const pugi::xml_document& doc,
                                         const std::string& action, httplib::Response& res) {
  const int token = CheckUsernameToken(Child(doc, "Envelope"), options_.user, options_.password);
  if (token != 0 && req.has_header("Authorization")) ++double_credentials_;
  if (options_.user.empty() || IsPreAuth(action)) return true;
  if (options_.behaviour.http_digest_only) {  // the token is not even looked at
    if (Authorised(req)) return true;
    Challenge(req, res);
    return false;
  }
  if (token < 0 || (token == 0 && options_.behaviour.ws_security_only)) {
    ++auth_rejections_;
    SetFault(res, "env:Sender", {"ter:NotAuthorized"}, "Sender not authorized");
    return false;
  }
  if (token == 0 && !Authorised(req)) {
    Challenge(req, res);
    return false;
  }
  return true;
}

void CameraEmulator::Impl::HandleSoap(const httplib::Request& req, httplib::Response& res) {
  AnswerSoap(req, res);
  if (options_.record_soap) {
    std::lock_guard<std::mutex> lock(record_mutex_);
    if (recorded_.size() < kMaxRecorded) {
      if (!req.body.empty()) recorded_.push_back(req.body);
      recorded_.push_back(res.body);
    }
  }
}

void CameraEmulator::Impl::AnswerSoap(const httplib::Request& req, httplib::Response& res) {
  if (RefuseEmptyPost(req, res)) return;
  pugi::xml_document doc;
  if (!doc.load_buffer(req.body.data(), req.body.size())) {
    SetFault(res, "env:Sender", {"ter:WellFormed"}, "the request is not XML");
    return;
  }
  const pugi::xml_node request = SoapRequestElement(doc);
  if (!request) {
    SetFault(res, "env:Sender", {"ter:WellFormed"}, "no SOAP 1.2 Envelope/Body request element");
    return;
  }
  const std::string action = LocalName(request.name());
  if (!AuthoriseSoap(req, doc, action, res)) return;
  const std::string reply = SoapAction(action, request, res);
  if (!reply.empty()) res.set_content(reply, "application/soap+xml; charset=utf-8");
}

OnvifReplyContext CameraEmulator::Impl::ReplyContext() const {
  OnvifReplyContext c;
  c.base_url = BaseUrl();
  c.limits = limits_;
  c.jpeg_quality = options_.jpeg_quality;
  c.stream_fps = options_.stream_fps;
  c.model = camera_.Describe();
  c.whitespace_in_uris = options_.behaviour.whitespace_in_uris;
  c.username_token = options_.behaviour.advertise_username_token;
  c.http_digest = !options_.behaviour.ws_security_only;
  return c;
}

// The profile a request names (ProfileToken), checked: ter:NoProfile otherwise.
bool CameraEmulator::Impl::KnownProfile(pugi::xml_node request, httplib::Response& res) {
  const std::string token = TrimmedText(Child(request, "ProfileToken"));
  if (token == "profile_1") return true;
  SetFault(res, "env:Sender", {"ter:InvalidArgVal", "ter:NoProfile"},
           "the requested profile token '" + token + "' does not exist");
  return false;
}

// The reply text, or "" with `res` set to a fault.
std::string CameraEmulator::Impl::SoapAction(const std::string& action, pugi::xml_node request,
                                             httplib::Response& res) {
  using Reply = std::string (*)(const OnvifReplyContext&);
  static const std::map<std::string, Reply> kReplies = {
      {"GetSystemDateAndTime", [](const OnvifReplyContext&) { return GetSystemDateAndTimeReply(); }},
      {"GetCapabilities", &GetCapabilitiesReply},
      {"GetServiceCapabilities", &GetServiceCapabilitiesReply},
      {"GetDeviceInformation", &GetDeviceInformationReply},
      {"GetProfiles", &GetProfilesReply},
      {"GetVideoSources", &GetVideoSourcesReply},
      {"GetConfigurations", &GetConfigurationsReply},
      {"GetConfigurationOptions", &GetConfigurationOptionsReply},
      {"GetNodes", &GetNodesReply},
  };
  // Calls about one media profile.
  using ProfileReply = std::string (Impl::*)(pugi::xml_node, httplib::Response&);
  static const std::map<std::string, ProfileReply> kProfileReplies = {
      {"GetSnapshotUri", &Impl::SoapGetSnapshotUri}, {"GetStreamUri", &Impl::SoapGetStreamUri},
      {"AbsoluteMove", &Impl::SoapAbsoluteMove},     {"GetStatus", &Impl::SoapGetStatus},
      {"Stop", &Impl::SoapStop},
  };
  if (const auto it = kReplies.find(action); it != kReplies.end()) return it->second(ReplyContext());
  if (action == "GetServices") {
    return GetServicesReply(ReplyContext(), TrimmedText(Child(request, "IncludeCapability")) == "true");
  }
  if (const auto it = kProfileReplies.find(action); it != kProfileReplies.end()) {
    if (!KnownProfile(request, res)) return "";
    return (this->*(it->second))(request, res);
  }
  SetFault(res, "env:Receiver", {"ter:ActionNotSupported"}, "the emulator does not implement " + action);
  return "";
}

std::string CameraEmulator::Impl::SoapGetSnapshotUri(pugi::xml_node, httplib::Response&) {
  return GetSnapshotUriReply(ReplyContext());
}

std::string CameraEmulator::Impl::SoapGetStreamUri(pugi::xml_node, httplib::Response&) {
  return GetStreamUriReply(ReplyContext());
}

std::string CameraEmulator::Impl::SoapStop(pugi::xml_node, httplib::Response&) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = wall_.Now();
  if (now < move_end_) move_end_ = now;  // plays the rest of the move back at once (the camera already moved)
  return OnvifEnvelope("<tptz:StopResponse/>");
}

// The AbsoluteMove target from its Position element, in the camera's units.
Result<PtzPosition> CameraEmulator::Impl::AbsoluteMoveTarget(pugi::xml_node position, bool* spherical) {
  const PtzLimits& l = limits_;
  PtzPosition target = Position();
  *spherical = false;
  if (const pugi::xml_node pan_tilt = Child(position, "PanTilt")) {
    const std::string space = pan_tilt.attribute("space").as_string();
    *spherical = space == kPanTiltSphericalDegrees;
    if (!space.empty() && !*spherical && space != kPanTiltGenericSpace) {
      return MakeError(ErrorCode::kInvalidArgument, "PanTilt space '" + space + "' is not supported");
    }
    const double x = pan_tilt.attribute("x").as_double(), y = pan_tilt.attribute("y").as_double();
    if (*spherical) {
      target.pan = x * kDeg;
      target.tilt = y * kDeg;
    } else {
      if (x < -1 || x > 1 || y < -1 || y > 1) {
        return MakeError(ErrorCode::kInvalidArgument, "PanTilt x, y outside [-1, 1] of PositionGenericSpace");
      }
      target.pan = MapRange(x, -1, 1, l.min_pan, l.max_pan);
      target.tilt = MapRange(y, -1, 1, l.min_tilt, l.max_tilt);
    }
  }
  if (const pugi::xml_node zoom = Child(position, "Zoom")) {
    const double z = zoom.attribute("x").as_double();
    if (z < 0 || z > 1) {
      return MakeError(ErrorCode::kInvalidArgument, "Zoom x outside [0, 1] of PositionGenericSpace");
    }
    target.zoom = MapRange(z, 0, 1, l.min_zoom, l.max_zoom);
  }
  return target;
}

std::string CameraEmulator::Impl::SoapAbsoluteMove(pugi::xml_node request, httplib::Response& res) {
  const pugi::xml_node position = Child(request, "Position");
  bool spherical = false;
  auto target = AbsoluteMoveTarget(position, &spherical);
  std::vector<std::string> subcodes = {"ter:InvalidArgVal"};
  if (options_.behaviour.nested_fault_subcodes) subcodes.push_back("ter:InvalidPosition");
  if (!target.ok()) {
    SetFault(res, "env:Sender", subcodes, target.error().message);
    return "";
  }
  double speed = 1.0;
  if (const pugi::xml_node s = Child(Child(request, "Speed"), "PanTilt")) speed = s.attribute("x").as_double(1.0);
  if (!(speed > 0)) speed = 1.0;
  if (speed > 1) speed = 1.0;
  const Status moved = Move(*target, speed);
  WakeStreams();
  if (!moved.ok()) {
    SetFault(res, "env:Sender", subcodes, moved.error().message);
    return "";
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (Child(position, "PanTilt")) onvif_spherical_ = spherical;
  }
  return OnvifEnvelope("<tptz:AbsoluteMoveResponse/>");
}

std::string CameraEmulator::Impl::SoapGetStatus(pugi::xml_node, httplib::Response&) {
  using Mode = EmulatorBehaviour::MoveStatusMode;
  const PtzPosition p = Position();
  const bool moving = Moving(wall_.Now());
  bool spherical = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    spherical = onvif_spherical_ && !options_.behaviour.status_in_default_space;
  }
  std::string state;
  if (options_.onvif_move_status && options_.behaviour.move_status == Mode::kIdleMoving) {
    state = moving ? "MOVING" : "IDLE";
  } else if (options_.onvif_move_status && options_.behaviour.move_status == Mode::kUnknown) {
    state = "UNKNOWN";
  }
  return GetStatusReply(ReplyContext(), p, spherical, state, options_.behaviour.zoom_in_status);
}

Status CameraEmulator::Impl::Init() {
  PS_RETURN_IF_ERROR(GrabInitialFrame());
  server_.set_keep_alive_max_count(100000);
  server_.set_tcp_nodelay(true);  // no Nagle delay on small replies (loopback overhead)
  server_.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    const long n = ++requests_;
    if (options_.latency_ms > 0) {
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(options_.latency_ms));
    }
    const bool stream = req.path == "/axis-cgi/mjpg/video.cgi" || req.path == "/onvif/stream.mjpg";
    if (options_.fail_every > 0 && !stream && n % options_.fail_every == 0) {
      ++injected_;
      res.status = 500;
      if (options_.protocol == CameraEmulatorOptions::Protocol::kOnvif && req.method == "POST") {
        res.set_content(OnvifFault("env:Receiver", {"ter:Action"}, "injected failure (--fail-every)"),
                        "application/soap+xml");
      } else {
        res.set_content("Error: injected failure (--fail-every)\n", "text/plain");
      }
      return httplib::Server::HandlerResponse::Handled;
    }
    const bool soap = req.method == "POST" && req.path.rfind("/onvif/", 0) == 0;
    if (!soap && !Authorised(req)) {
      Challenge(req, res);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  if (options_.protocol == CameraEmulatorOptions::Protocol::kVapix) {
    server_.Get("/axis-cgi/com/ptz.cgi",
                [this](const httplib::Request& req, httplib::Response& res) { HandlePtzCgi(req, res); });
    server_.Get("/axis-cgi/mjpg/video.cgi",
                [this](const httplib::Request& req, httplib::Response& res) { HandleStream(req, res); });
    server_.Get("/axis-cgi/jpg/image.cgi",
                [this](const httplib::Request& req, httplib::Response& res) { HandleSnapshot(req, res); });
  } else {
    for (const char* path : {"/onvif/device_service", "/onvif/media_service", "/onvif/ptz_service"}) {
      server_.Post(path, [this](const httplib::Request& req, httplib::Response& res) { HandleSoap(req, res); });
    }
    server_.Get("/onvif/snapshot.jpg",
                [this](const httplib::Request& req, httplib::Response& res) { HandleSnapshot(req, res); });
    server_.Get("/onvif/stream.mjpg",
                [this](const httplib::Request& req, httplib::Response& res) { HandleStream(req, res); });
  }
  if (options_.port == 0) {
    port_ = server_.bind_to_any_port(options_.host);
    if (port_ <= 0) {
      return MakeError(ErrorCode::kIo, "camera emulator: cannot listen on " + options_.host + " (any port)");
    }
  } else {
    if (!server_.bind_to_port(options_.host, options_.port)) {
      return MakeError(ErrorCode::kIo, "camera emulator: cannot listen on " + options_.host + ":" +
                                           std::to_string(options_.port) + " (in use or not a local address)");
    }
    port_ = options_.port;
  }
  return Status::Ok();
}

CameraEmulator::CameraEmulator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Result<std::unique_ptr<CameraEmulator>> CameraEmulator::Start(PtzCamera& camera,
                                                              const CameraEmulatorOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  auto impl = std::make_unique<Impl>(camera, options);
  PS_RETURN_IF_ERROR(impl->Init());
  Impl* raw = impl.get();
  raw->thread_ = std::thread([raw] { raw->Serve(); });
  // Wait until the server accepts connections.
  for (int i = 0; i < 2000 && !raw->server_.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return std::unique_ptr<CameraEmulator>(new CameraEmulator(std::move(impl)));
}

CameraEmulator::~CameraEmulator() { Stop(); }

void CameraEmulator::Stop() {
  if (!impl_) return;
  impl_->Stop();
  if (impl_->thread_.joinable()) impl_->thread_.join();
}

void CameraEmulator::Wait() {
  if (impl_ && impl_->thread_.joinable()) impl_->thread_.join();
}

int CameraEmulator::port() const { return impl_->port_; }

std::vector<std::string> CameraEmulator::RecordedSoap() const {
  std::lock_guard<std::mutex> lock(impl_->record_mutex_);
  return impl_->recorded_;
}
const std::string& CameraEmulator::host() const { return impl_->options_.host; }

CameraEmulator::Stats CameraEmulator::stats() const {
  Stats s;
  s.requests = impl_->requests_;
  s.moves = impl_->moves_;
  s.camera_time_s = impl_->camera_time_;
  s.injected_failures = impl_->injected_;
  s.auth_rejections = impl_->auth_rejections_;
  s.frames_streamed = impl_->frames_streamed_;
  s.stream_drops = impl_->stream_drops_;
  s.emulator_compute_s = impl_->compute_s_;
  s.interrupted_moves = impl_->interrupted_moves_;
  s.empty_posts = impl_->empty_posts_;
  s.digest_challenges = impl_->digest_challenges_;
  s.stale_nonces = impl_->stale_nonces_;
  s.digest_replays = impl_->digest_replays_;
  s.double_credentials = impl_->double_credentials_;
  s.soap_faults = impl_->soap_faults_;
  return s;
}

}  // namespace plantshadow
