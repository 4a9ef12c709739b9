// ShadowServer: the digital shadow over HTTP for programs and people (issue 8, item 4).
//
// JSON REST API (every error is 4xx/5xx with {"error": "..."}):
//   GET  /api/layout                      the newest capture's layout.json
//   GET  /api/captures[?limit=N]          captures, newest first
//   GET  /api/captures/ID                 one capture's record and export digests
//   GET  /api/captures/ID/layout|report|observations|changes
//   GET  /api/captures/ID/plan            hall size and facility footprints (from the
//                                         capture's plant file) with their poses
//   GET  /api/changes?since=ID[&until=ID] change report between two captures
//                                         (until: default the newest)
//   GET  /api/exports                     files of the export folder with digests
//   GET  /api/exports/NAME                one of them; NAME must be a file the listing
//                                         holds (no '..', no absolute path, no symlink):
//                                         nothing outside the export folder is ever read
//   POST /api/capture                     runs a capture; needs `Authorization: Bearer
//                                         TOKEN` (403 when the server has no token: read-only)
//   GET  /, /viewer.js, /viewer.css       the web viewer (web/, embedded at build time)
// Listens on 127.0.0.1 unless told otherwise. The database is opened read-only;
// the newest layout is cached and re-read when a newer capture is committed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "plantshadow/core/error.h"

namespace httplib {
class Server;
}

namespace plantshadow {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                        // 0: any free port (see ShadowServer::port())
  std::optional<std::string> token;       // enables POST /api/capture
  std::filesystem::path export_dir;       // empty: the newest capture's export folder
  int threads = 128;  // worker threads; a keep-alive client holds one, so more than the readers expected
  Status Check() const;
};

// "HOST:PORT" -> host, port. Errors name the text.
Status ParseListen(const std::string& text, ServeOptions* options);

// Runs one capture for POST /api/capture; returns a JSON body (or an error, 500).
using TriggerCapture = std::function<Result<std::string>()>;

class ShadowServer {
 public:
  static Result<std::unique_ptr<ShadowServer>> Create(const std::filesystem::path& db, ServeOptions options,
                                                      TriggerCapture trigger = nullptr);
  ~ShadowServer();

  // Binds the socket (port 0: a free one). Errors: the address is taken or invalid.
  Status Bind();
  int port() const { return port_; }
  // Serves until Stop() (blocks). Call Bind() first.
  Status Listen();
  void Stop();

 private:
  struct State;
  ShadowServer(std::unique_ptr<State> state, ServeOptions options);
  void Routes();

  std::unique_ptr<State> state_;
  std::unique_ptr<httplib::Server> http_;
  ServeOptions options_;
  int port_ = 0;
};

}  // namespace plantshadow
