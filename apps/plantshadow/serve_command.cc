// `plantshadow serve --db FILE [--listen 127.0.0.1:8080] [--token-file F]
//  [--exports DIR] [--plant FILE]`: the REST API and the web viewer over the
// history (server/shadow_server.h). Read-only unless a token file is given; with
// one (and --plant), POST /api/capture with `Authorization: Bearer TOKEN` runs one
// full capture into the same history. Listens on loopback unless told otherwise.
#include <sys/stat.h>

#include <csignal>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "command.h"
#include "plantshadow/core/atomic_file.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/server/shadow_server.h"
#include "plantshadow/capture/session.h"

namespace plantshadow::cli {
namespace {

ShadowServer* g_server = nullptr;
extern "C" void OnServeSignal(int) {
  if (g_server) g_server->Stop();
}

Result<std::string> LoadToken(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return MakeError(ErrorCode::kIo, path + ": cannot read the token file");
  if ((st.st_mode & 077) != 0)
    return MakeError(ErrorCode::kAuth, path + ": the token file must not be readable by group or others (chmod 600)");
  auto text = ReadFile(path);
  if (!text.ok()) return text.error();
  std::string token = *text;
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' ')) token.pop_back();
  if (token.size() < 16 || token.find_first_of(" \t\r\n") != std::string::npos)
    return MakeError(ErrorCode::kAuth, path + ": the token must be one line of at least 16 characters without spaces");
  return token;
}

// POST /api/capture: one full capture session on the virtual camera into the
// served history (and into `out`, if given); answers what was stored.
Result<std::string> TriggeredCapture(const Plant& plant, const std::string& yaml, const std::string& db,
                                     const std::string& out, const std::filesystem::path& model_dir) {
  SessionOptions options;
  options.camera.uri = "sim:";
  options.plant_yaml = yaml;
  options.model_dir = model_dir;
  options.out_dir = out;
  options.history_db = db;
  auto session = CaptureSession::Open(plant, options);
  if (!session.ok()) return session.error();
  auto detector = AprilTagDetector::Create(DetectorOptionsFor(plant, DefaultCameraProfile()));
  if (!detector.ok()) return detector.error();
  auto capture = session->Scan(*detector);
  if (!capture.ok()) return capture.error();
  auto recorded = session->Write(*capture);
  if (!recorded.ok()) return recorded.error();
  return nlohmann::json{{"capture", (*recorded)->capture_id},
                        {"kind", ToString(CaptureKind::kFull)},
                        {"camera_seconds", capture->solution.shadow.camera_seconds},
                        {"changed", (*recorded)->changed}}
             .dump() +
         "\n";
}

RunFn SetupServe(CLI::App& sub) {
  struct Args {
    std::string db, listen = "127.0.0.1:8080", token_file, exports, plant, out;
    int threads = 32;
    std::vector<std::string> allow_hosts, cors_origins;
  };
  auto args = std::make_shared<Args>();
  sub.add_option("--db", args->db, "History database (written by watch)")->required();
  sub.add_option("--listen", args->listen, "HOST:PORT (default 127.0.0.1:8080; port 0: any free port)");
  sub.add_option("--token-file", args->token_file, "File with the token that allows POST /api/capture (mode 600)");
  sub.add_option("--exports", args->exports, "Export folder to serve (default: the newest capture's)");
  sub.add_option("--plant", args->plant, "Plant file for triggered captures (virtual camera)");
  sub.add_option("--out", args->out, "Export folder a triggered capture writes (default: none)");
  sub.add_option("--threads", args->threads, "Worker threads (default 32; they serve complete requests only)");
  sub.add_option("--allow-host", args->allow_hosts,
                 "Host name clients may use besides IP addresses and localhost (repeatable; others get 421)");
  sub.add_option("--cors-origin", args->cors_origins,
                 "Origin whose web pages may read the API, e.g. https://planner.example (repeatable; default none)");
  return [args] {
    ServeOptions options;
    if (const Status s = ParseListen(args->listen, &options); !s.ok()) return Fail(s.error().message);
    options.threads = args->threads;
    options.allowed_hosts = args->allow_hosts;
    options.cors_origins = args->cors_origins;
    options.export_dir = args->exports;
    if (!args->token_file.empty()) {
      auto token = LoadToken(args->token_file);
      if (!token.ok()) return Fail(token.error().message);
      options.token = *token;
    }
    TriggerCapture trigger;
    std::shared_ptr<Plant> plant;
    std::string yaml;
    if (!args->plant.empty()) {
      auto text = ReadFile(args->plant);
      if (!text.ok()) return Fail(text.error().message);
      yaml = *text;
      auto loaded = LoadPlantFile(args->plant);
      if (!loaded.ok()) return Fail(loaded.error().message);
      plant = std::make_shared<Plant>(*loaded);
      const std::string db = args->db, out = args->out;
      const std::filesystem::path model_dir = std::filesystem::path(args->plant).parent_path();
      trigger = [plant, yaml, db, out, model_dir] { return TriggeredCapture(*plant, yaml, db, out, model_dir); };
    }
    auto server = ShadowServer::Create(args->db, options, trigger);
    if (!server.ok()) return Fail(server.error().message);
    if (const Status s = (*server)->Bind(); !s.ok()) return Fail(s.error().message);
    if (options.host != "127.0.0.1" && options.host != "::1" && options.host != "localhost")
      std::fprintf(stderr, "plantshadow: warning: serving on %s, not only on this machine%s\n", options.host.c_str(),
                   options.token ? " (captures need the token)" : "");
    std::printf("serving %s on http://%s:%d/ (%s)\n", args->db.c_str(), options.host.c_str(), (*server)->port(),
                options.token ? "captures need the token" : "read-only");
    std::fflush(stdout);
    g_server = server->get();
    std::signal(SIGINT, OnServeSignal);
    std::signal(SIGTERM, OnServeSignal);
    const Status s = (*server)->Listen();
    g_server = nullptr;
    if (!s.ok()) return Fail(s.error().message);
    return 0;
  };
}

}  // namespace

PLANTSHADOW_COMMAND(serve, "serve", "REST API and web viewer of the history (read-only by default)", SetupServe);

}  // namespace plantshadow::cli
