// CameraEmulator: serves a PtzCamera (the virtual camera) over the Axis VAPIX or
// the ONVIF protocol on real HTTP (cpp-httplib), so the real drivers and third-
// party clients can be tested against it.
//
// Contract:
// - Listens on options.host (loopback by default) and options.port (0: a free
//   port, see port()). Every request except ONVIF GetSystemDateAndTime needs the
//   credentials when options.user is set: HTTP Digest (digest_auth.h) for VAPIX,
//   the snapshot and the stream; for ONVIF SOAP either a valid WS-UsernameToken
//   PasswordDigest (ws_security.h) or HTTP Digest. Wrong credentials: HTTP 401
//   (a challenge) or, for a wrong WS-UsernameToken, HTTP 400 with ter:NotAuthorized.
// - A move (VAPIX ptz.cgi, ONVIF AbsoluteMove) runs on the camera at once:
//   MoveAbsolute, WaitUntilIdle, GrabFrame; the camera time dt that took is
//   played back on the wall clock over time_scale * dt seconds: meanwhile the
//   position moves linearly from the old to the new reading (ONVIF MoveStatus
//   MOVING) and the stream and snapshots keep the frame from before the move;
//   afterwards the new reading and the new frame. stats().camera_time_s sums the
//   camera time simulated. Commands during a move end the previous one at once.
// - Frames are JPEG (jpeg_quality) of the camera's GrabFrame() image; between
//   moves the same frame is served again (no re-rendering).
// - VAPIX: /axis-cgi/com/ptz.cgi (pan, tilt, zoom, speed, query=position|limits;
//   a bad value answers 200 "Error: ..."), /axis-cgi/mjpg/video.cgi
//   (multipart/x-mixed-replace at stream_fps), /axis-cgi/jpg/image.cgi.
//   ONVIF (SOAP 1.2 on /onvif/device_service, /onvif/media_service,
//   /onvif/ptz_service): GetSystemDateAndTime, GetCapabilities, GetServices,
//   GetDeviceInformation, GetProfiles, GetVideoSources, GetSnapshotUri,
//   GetConfigurations, GetConfigurationOptions, GetNodes, AbsoluteMove, GetStatus,
//   Stop; snapshots on /onvif/snapshot.jpg. PanTilt spaces: PositionGenericSpace
//   (the default; x, y in [-1, 1] over the camera's limits) and
//   SphericalPositionSpaceDegrees; zoom PositionGenericSpace [0, 1].
//   GetStatus reports in the space of the last AbsoluteMove.
// - Stream timing: stream_fps, and with push_frame_at_rest a move's new frame is
//   pushed the moment the move's playback ends.
// - Faults: latency_ms before every reply; stream_delay_ms between taking a
//   stream frame and writing it (an encoder and network pipeline, or a client
//   reading the stream late: parts arrive after newer positions were answered); drop_stream_after N closes each stream
//   connection after N frames; fail_every N answers every Nth request (stream
//   excluded) with HTTP 500.
// Not emulated: ONVIF nonce replay checks and Created freshness, event service,
// RTSP; VAPIX parameters other than the ones above.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "plantshadow/camera/emulator/personality.h"
#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/core/error.h"

namespace plantshadow {

struct CameraEmulatorOptions {
  enum class Protocol { kVapix, kOnvif };
  Protocol protocol = Protocol::kVapix;
  std::string host = "127.0.0.1";
  int port = 0;
  double time_scale = 1.0;  // wall seconds per camera second of a move (0: instantaneous)
  double latency_ms = 0;
  double stream_delay_ms = 0;  // each MJPEG part is written this long after it was taken
  int drop_stream_after = 0;  // 0: never
  int fail_every = 0;         // 0: never
  int truncate_snapshot_every = 0;  // every Nth snapshot JPEG cut to half its bytes (0: never)
  std::string user;           // empty: no authentication
  std::string password;
  double stream_fps = 25;
  // The MJPEG stream sends a move's new frame as soon as the move has played back
  // instead of at the next 1/stream_fps tick (a real camera's first frame after
  // rest comes within one frame period; this takes that wait out of the drivers'
  // per-move time). Between moves the stream keeps stream_fps.
  bool push_frame_at_rest = true;
  int jpeg_quality = 95;
  // ONVIF GetStatus carries MoveStatus (optional in ONVIF: without it a client
  // cannot tell a moving camera from a stopped one but by its position).
  bool onvif_move_status = true;
  // Keep every SOAP request and reply (RecordedSoap(); for the schema checks).
  bool record_soap = false;
  // How the camera behaves where the protocols leave it free (personality.h).
  EmulatorBehaviour behaviour;
  Status Check() const;
};

Result<CameraEmulatorOptions::Protocol> ParseEmulatorProtocol(const std::string& name);

class CameraEmulator {
 public:
  struct Stats {
    long requests = 0;
    long moves = 0;
    double camera_time_s = 0;
    long injected_failures = 0;
    long auth_rejections = 0;
    long frames_streamed = 0;
    long stream_drops = 0;
    double emulator_compute_s = 0;  // wall time inside moves (camera calls, rendering, JPEG encoding)
    long interrupted_moves = 0;     // moves a newer command cut short (behaviour.newest_command_wins)
    long empty_posts = 0;           // SOAP POSTs without a body (libcurl's Digest probe)
    long double_credentials = 0;    // SOAP requests with both HTTP Authorization and a WS-UsernameToken
    long soap_faults = 0;
    long digest_challenges = 0;     // 401s with a Digest challenge (stale ones included)
    long stale_nonces = 0;          // of them with stale=true
    long digest_replays = 0;        // requests whose nc did not grow on its nonce
  };

  // Starts serving `camera` (which must outlive the emulator) on a thread of its own.
  static Result<std::unique_ptr<CameraEmulator>> Start(PtzCamera& camera, const CameraEmulatorOptions& options);
  ~CameraEmulator();
  CameraEmulator(const CameraEmulator&) = delete;
  CameraEmulator& operator=(const CameraEmulator&) = delete;

  int port() const;
  const std::string& host() const;
  Stats stats() const;
  // With options.record_soap: every SOAP request (with a body) and reply, in order.
  std::vector<std::string> RecordedSoap() const;
  // Blocks until Stop() is called from another thread (or a signal handler's flag).
  void Wait();
  void Stop();

  class Impl;

 private:
  explicit CameraEmulator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace plantshadow
