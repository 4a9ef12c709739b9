// MjpegReader: a background thread that reads an MJPEG stream over HTTP
// (libcurl, Digest) and keeps only the newest JPEG part with its arrival time.
//
// Contract:
// - Start() begins reading `url`; the boundary comes from the reply's
//   Content-Type (mjpeg_parser.h). A dropped or refused connection is retried
//   after `reconnect_delay_s`, forever, until Stop() (or the destructor).
// - Newest() returns the newest complete part (image/jpeg or no content type),
//   its arrival time on `clock` and a sequence number that grows by one per part;
//   WaitNewer(t, timeout) waits for a part that arrived at or after t.
// - last_error() tells why the stream is not delivering (for the snapshot
//   fallback and for messages); it never holds the password.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "plantshadow/core/clock.h"
#include "plantshadow/core/error.h"

namespace plantshadow {

struct MjpegFrameBytes {
  std::string jpeg;
  double arrival = 0;  // seconds on the reader's clock
  long sequence = 0;
};

class MjpegReader {
 public:
  MjpegReader(std::string url, std::string user, std::string password, Clock& clock,
              double reconnect_delay_s = 0.5);
  ~MjpegReader();
  MjpegReader(const MjpegReader&) = delete;
  MjpegReader& operator=(const MjpegReader&) = delete;

  void Start();
  void Stop();
  std::optional<MjpegFrameBytes> Newest() const;
  // The newest part that arrived at or after `not_before`, waiting up to timeout_s.
  std::optional<MjpegFrameBytes> WaitNewer(double not_before, double timeout_s) const;
  std::string last_error() const;
  long connections() const { return connections_.load(); }

 private:
  void Run();
  struct Session;
  friend struct Session;
  void OnPart(std::string jpeg);
  void SetError(std::string message);

  std::string url_;
  std::string user_;
  std::string password_;
  Clock& clock_;
  double reconnect_delay_s_;
  std::atomic<bool> stop_{false};
  std::atomic<long> connections_{0};
  std::thread thread_;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::optional<MjpegFrameBytes> newest_;
  std::string last_error_ = "not started";
};

}  // namespace plantshadow
