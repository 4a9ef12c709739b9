#include "plantshadow/server/shadow_server.h"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <mutex>
#include <set>

#include <nlohmann/json.hpp>

#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/listen_address.h"
#include "plantshadow/core/output_folder.h"
#include "plantshadow/core/units.h"
#include "plantshadow/history/change_detection.h"
#include "plantshadow/history/history_db.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/server/http_gate.h"
#include "plantshadow/server/viewer_assets.h"

// Last: <resolv.h> (pulled in by httplib.h) defines the macro _res, a parameter name in Eigen.
#include <httplib.h>

namespace plantshadow {

using nlohmann::json;

Status ServeOptions::Check() const {
  if (host.empty()) return MakeError(ErrorCode::kInvalidArgument, "serve: --listen needs a host");
  if (port < 0 || port > 65535) return MakeError(ErrorCode::kInvalidArgument, "serve: port must be in 0..65535");
  if (threads < 1 || threads > 1024) return MakeError(ErrorCode::kInvalidArgument, "serve: threads must be in 1..1024");
  if (!(header_timeout_s > 0.0 && header_timeout_s <= 600.0) || !(idle_timeout_s > 0.0 && idle_timeout_s <= 600.0))
    return MakeError(ErrorCode::kInvalidArgument, "serve: header and idle timeouts must be in (0, 600] s");
  if (max_connections_per_client < 1)
    return MakeError(ErrorCode::kInvalidArgument, "serve: max_connections_per_client must be >= 1");
  for (const auto& origin : cors_origins) {
    if (origin.rfind("http://", 0) != 0 && origin.rfind("https://", 0) != 0)
      return MakeError(ErrorCode::kInvalidArgument,
                       "serve: CORS origin \"" + origin + "\" must be scheme://host[:port], e.g. https://planner.example");
  }
  if (token && token->size() < 16)
    return MakeError(ErrorCode::kInvalidArgument, "serve: the token must have at least 16 characters");
  return Status::Ok();
}

Status ParseListen(const std::string& text, ServeOptions* options) {
  auto address = ParseListenAddress(text, "--listen");
  if (!address.ok()) return address.error();
  options->host = address->host;
  options->port = address->port;
  return Status::Ok();
}

namespace {

// The viewer's plan of capture `id`: the hall, its columns and landmarks, and
// every facility's footprint at its captured pose with its covariance.
Result<json> PlanJson(std::int64_t id, const std::string& plant_yaml, const std::string& layout_json) {
  auto plant = ParsePlantYaml(plant_yaml, "capture " + std::to_string(id) + " plant file");
  if (!plant.ok()) return plant.error();
  auto shadow = ShadowFromJson(layout_json, "capture " + std::to_string(id));
  if (!shadow.ok()) return shadow.error();
  json j = {{"capture", id}, {"hall", {{"name", plant->hall_name}, {"length", plant->hall.length}, {"width", plant->hall.width}}}};
  j["columns"] = json::array();
  for (const auto& col : plant->hall.columns)
    j["columns"].push_back({{"id", col.id}, {"x", col.centre.x()}, {"y", col.centre.y()}, {"sx", col.size.x()}, {"sy", col.size.y()}});
  j["landmarks"] = json::array();
  for (const auto& l : plant->landmarks) j["landmarks"].push_back({{"id", l.id}, {"x", l.position.x()}, {"y", l.position.y()}});
  j["facilities"] = json::array();
  for (const auto& f : plant->facilities) {
    const FacilityResult* r = shadow->FindFacility(f.id);
    json jf = {{"id", f.id}, {"name", f.name}, {"kind", f.kind}, {"found", r && r->found}};
    // Footprint in the facility frame: the box's, or 1 m square for a model.
    const bool box = f.shape.kind == Shape::Kind::kBox;
    jf["footprint"] = {{"cx", box ? f.shape.origin.x() : 0.0}, {"cy", box ? f.shape.origin.y() : 0.0},
                       {"sx", box ? f.shape.size.x() : 1.0}, {"sy", box ? f.shape.size.y() : 1.0}};
    if (r && r->found) {
      jf["pose"] = {{"x", r->plant_from_facility.position.x()}, {"y", r->plant_from_facility.position.y()},
                    {"yaw_deg", RadToDeg(r->plant_from_facility.yaw)}};
      jf["covariance_xy"] = {r->covariance(0, 0), r->covariance(0, 1), r->covariance(1, 1)};
      jf["sigma_yaw_deg"] = RadToDeg(r->SigmaYaw());
    }
    j["facilities"].push_back(jf);
  }
  return j;
}

}  // namespace

struct ShadowServer::State {
  std::mutex mutex;  // guards db and the cache
  HistoryDb db;
  TriggerCapture trigger;
  std::mutex trigger_mutex;
  std::optional<std::int64_t> latest_id;
  std::string latest_layout;
  std::string latest_export_dir;
  std::chrono::steady_clock::time_point checked{};
  explicit State(HistoryDb d) : db(std::move(d)) {}

  // Re-reads the newest capture if one was committed since (checked at most every 50 ms).
  Status Refresh(bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - checked < std::chrono::milliseconds(50)) return Status::Ok();
    checked = now;
    auto id = db.LatestCaptureId();
    if (!id.ok()) return id.error();
    if (*id == latest_id) return Status::Ok();
    if (!id->has_value()) {
      latest_id.reset();
      latest_layout.clear();
      return Status::Ok();
    }
    auto c = db.GetCapture(**id);
    if (!c.ok()) return c.error();
    latest_id = *id;
    latest_layout = c->layout_json;
    latest_export_dir = c->record.export_dir;
    return Status::Ok();
  }
};

namespace {

void SendError(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  // The message may quote the request (a path, a Host header): invalid UTF-8
  // there is replaced, not thrown (found by fuzz/mutation_fuzz_test.cc: an
  // uncaught type_error 316 ended the server).
  res.set_content(json{{"error", message}, {"status", status}}.dump(-1, ' ', false, json::error_handler_t::replace) + "\n",
                  "application/json");
}

void SendJson(httplib::Response& res, const std::string& body) { res.set_content(body, "application/json"); }

// The host part of a Host header: "[::1]:8080" -> "::1", "Example:80" -> "example".
std::string HostName(const std::string& header) {
  std::string host = header;
  if (!host.empty() && host.front() == '[') {
    const auto close = host.find(']');
    host = close == std::string::npos ? host : host.substr(1, close - 1);
  } else if (const auto colon = host.find(':'); colon != std::string::npos && host.find(':', colon + 1) == std::string::npos) {
    host = host.substr(0, colon);
  }
  std::transform(host.begin(), host.end(), host.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return host;
}

bool IsIpLiteral(const std::string& host) {
  unsigned char buffer[16];
  return ::inet_pton(AF_INET, host.c_str(), buffer) == 1 || ::inet_pton(AF_INET6, host.c_str(), buffer) == 1;
}

// DNS rebinding needs a name the attacker controls; an IP literal, localhost
// and the names the operator allowed are this server.
bool HostAllowed(const std::string& header, const ServeOptions& options) {
  const std::string host = HostName(header);
  if (host.empty()) return false;
  if (IsIpLiteral(host) || host == "localhost" || host == HostName(options.host)) return true;
  for (const auto& allowed : options.allowed_hosts)
    if (host == HostName(allowed)) return true;
  return false;
}

int StatusFor(const Error& e) {
  switch (e.code) {
    case ErrorCode::kNotFound: return 404;
    case ErrorCode::kInvalidArgument: return 400;
    default: return 500;
  }
}

// A capture id from the request: a positive decimal integer, else 400.
std::optional<std::int64_t> ParseId(const std::string& text) {
  if (text.empty() || text.size() > 18) return std::nullopt;
  for (char c : text)
    if (c < '0' || c > '9') return std::nullopt;
  const std::int64_t v = std::stoll(text);
  if (v <= 0) return std::nullopt;
  return v;
}

json RecordJson(const CaptureRecord& r) {
  return {{"id", r.id},
          {"captured_at", r.captured_at},
          {"kind", r.kind},
          {"plant", r.plant_name},
          {"plant_version", r.plant_version},
          {"plant_digest", r.plant_digest},
          {"camera", r.camera},
          {"camera_seconds", r.camera_seconds},
          {"facilities_found", r.facilities_found},
          {"facilities_total", r.facilities_total},
          {"changed", r.changed}};
}

std::string ContentType(const std::filesystem::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".csv") return "text/csv";
  if (ext == ".yaml") return "application/yaml";
  if (ext == ".aml" || ext == ".dae" || ext == ".xml") return "application/xml";
  if (ext == ".glb") return "model/gltf-binary";
  if (ext == ".pgm") return "image/x-portable-graymap";
  if (ext == ".png") return "image/png";
  if (ext == ".pdf") return "application/pdf";
  return "application/octet-stream";
}

// The committed export set of `dir` (core/output_folder.h): its current
// generation's regular files; hidden names (staging, generations, temporary
// files) and symlinks are never listed, so never served.
OutputListing ListExportFiles(const std::filesystem::path& dir) {
  auto listing = ListOutputFiles(dir);
  return listing.ok() ? *listing : OutputListing{};
}

}  // namespace

namespace {

GateOptions GateOptionsFor(const ServeOptions& options) {
  GateOptions gate;
  gate.header_timeout = std::chrono::milliseconds(static_cast<std::int64_t>(options.header_timeout_s * 1000));
  gate.idle_timeout = std::chrono::milliseconds(static_cast<std::int64_t>(options.idle_timeout_s * 1000));
  gate.workers = options.threads;
  gate.max_per_client = options.max_connections_per_client;
  return gate;
}

}  // namespace

ShadowServer::ShadowServer(std::unique_ptr<State> state, ServeOptions options)
    : state_(std::move(state)),
      http_(std::make_unique<GatedHttpServer>(GateOptionsFor(options))),
      options_(std::move(options)) {}

ShadowServer::~ShadowServer() { Stop(); }

Result<std::unique_ptr<ShadowServer>> ShadowServer::Create(const std::filesystem::path& db, ServeOptions options,
                                                           TriggerCapture trigger) {
  PS_RETURN_IF_ERROR(options.Check());
  auto opened = HistoryDb::Open(db, HistoryDb::Mode::kReadOnly);
  if (!opened.ok()) return opened.error();
  auto state = std::make_unique<State>(std::move(*opened));
  state->trigger = std::move(trigger);
  PS_RETURN_IF_ERROR(state->Refresh(true));
  std::unique_ptr<ShadowServer> server(new ShadowServer(std::move(state), std::move(options)));
  server->Routes();
  return server;
}

void ShadowServer::Routes() {
  http_->set_keep_alive_max_count(1000);
  http_->set_payload_max_length(1 << 16);
  RouteGate();
  RouteHistory();
  RouteExports();
  RouteCapture();
  RouteViewer();
}

void ShadowServer::RouteGate() {
  // Host check and CORS before any route (see the header).
  http_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!HostAllowed(req.get_header_value("Host"), options_)) {
      SendError(res, 421, "Host \"" + req.get_header_value("Host").substr(0, 100) +
                              "\" is not this server (allow it with serve --allow-host)");
      return httplib::Server::HandlerResponse::Handled;
    }
    const std::string origin = req.get_header_value("Origin");
    const bool cors = !origin.empty() && std::find(options_.cors_origins.begin(), options_.cors_origins.end(),
                                                   origin) != options_.cors_origins.end();
    if (cors) {
      res.set_header("Access-Control-Allow-Origin", origin);
      res.set_header("Vary", "Origin");
    }
    if (req.method == "OPTIONS") {
      if (!cors) {
        SendError(res, 403, "no cross-origin access for origin \"" + origin.substr(0, 100) + "\"");
        return httplib::Server::HandlerResponse::Handled;
      }
      res.status = 204;
      res.set_header("Access-Control-Allow-Methods", "GET");
      res.set_header("Access-Control-Max-Age", "600");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
}

void ShadowServer::RouteHistory() {
  State& st = *state_;
  httplib::Server& http = *http_;
  http.Get("/api/layout", [&st](const httplib::Request&, httplib::Response& res) {
    std::string body;
    {
      std::lock_guard<std::mutex> lock(st.mutex);
      const Status s = st.Refresh(false);
      if (!s.ok()) return SendError(res, 500, s.error().message);
      if (!st.latest_id) return SendError(res, 404, "the history has no capture yet");
      body = st.latest_layout;
      res.set_header("X-Capture-Id", std::to_string(*st.latest_id));
    }
    SendJson(res, body);
  });

  http.Get("/api/captures", [&st](const httplib::Request& req, httplib::Response& res) {
    int limit = 0;
    if (req.has_param("limit")) {
      const auto v = ParseId(req.get_param_value("limit"));
      if (!v || *v > 100000) return SendError(res, 400, "limit: expected an integer in 1..100000");
      limit = static_cast<int>(*v);
    }
    std::lock_guard<std::mutex> lock(st.mutex);
    auto list = st.db.ListCaptures(limit);
    if (!list.ok()) return SendError(res, 500, list.error().message);
    json j = json::array();
    for (const auto& r : *list) j.push_back(RecordJson(r));
    SendJson(res, j.dump(-1, ' ', false, json::error_handler_t::replace) + "\n");
  });
  RouteCaptureParts();
}

void ShadowServer::RouteCaptureParts() {
  State& st = *state_;
  httplib::Server& http = *http_;
  http.Get(R"(/api/captures/([^/]+)(?:/([a-z]+))?)", [&st](const httplib::Request& req, httplib::Response& res) {
    const auto id = ParseId(req.matches[1]);
    if (!id) return SendError(res, 400, "capture id \"" + std::string(req.matches[1]) + "\": expected a positive integer");
    const std::string part = req.matches[2];
    std::lock_guard<std::mutex> lock(st.mutex);
    auto c = st.db.GetCapture(*id);
    if (!c.ok()) return SendError(res, StatusFor(c.error()), c.error().message);
    if (part.empty()) {
      json j = RecordJson(c->record);
      j["exports"] = json::array();
      for (const auto& e : c->exports) j["exports"].push_back({{"name", e.name}, {"sha256", e.sha256}, {"bytes", e.bytes}});
      return SendJson(res, j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
    }
    if (part == "layout") return SendJson(res, c->layout_json);
    if (part == "report") return SendJson(res, c->report_json);
    if (part == "observations") return SendJson(res, c->observations_json);
    if (part == "changes") {
      if (c->changes_json.empty()) return SendError(res, 404, "capture " + std::to_string(*id) + " has nothing before it to compare with");
      return SendJson(res, c->changes_json);
    }
    if (part == "plan") {
      auto plan = PlanJson(*id, c->plant_yaml, c->layout_json);
      if (!plan.ok()) return SendError(res, 500, plan.error().message);
      return SendJson(res, plan->dump(-1, ' ', false, json::error_handler_t::replace) + "\n");
    }
    SendError(res, 404, "capture " + std::to_string(*id) + ": no part \"" + part + "\" (layout, report, observations, changes, plan)");
  });

  http.Get("/api/changes", [&st](const httplib::Request& req, httplib::Response& res) {
    if (!req.has_param("since")) return SendError(res, 400, "changes: parameter since=ID is required");
    const auto since = ParseId(req.get_param_value("since"));
    if (!since) return SendError(res, 400, "since: expected a positive capture id");
    std::lock_guard<std::mutex> lock(st.mutex);
    std::int64_t until = 0;
    if (req.has_param("until")) {
      const auto u = ParseId(req.get_param_value("until"));
      if (!u) return SendError(res, 400, "until: expected a positive capture id");
      until = *u;
    } else {
      const Status s = st.Refresh(true);
      if (!s.ok()) return SendError(res, 500, s.error().message);
      if (!st.latest_id) return SendError(res, 404, "the history has no capture yet");
      until = *st.latest_id;
    }
    auto a = st.db.GetCapture(*since);
    if (!a.ok()) return SendError(res, StatusFor(a.error()), a.error().message);
    auto b = st.db.GetCapture(until);
    if (!b.ok()) return SendError(res, StatusFor(b.error()), b.error().message);
    auto sa = ShadowFromJson(a->layout_json, "capture " + std::to_string(*since));
    auto sb = ShadowFromJson(b->layout_json, "capture " + std::to_string(until));
    if (!sa.ok()) return SendError(res, 500, sa.error().message);
    if (!sb.ok()) return SendError(res, 500, sb.error().message);
    auto report = DetectChanges(*sa, *sb);
    if (!report.ok()) return SendError(res, 500, report.error().message);
    report->before_capture = *since;
    report->after_capture = until;
    SendJson(res, ChangeReportToJson(*report));
  });
}

void ShadowServer::RouteExports() {
  State& st = *state_;
  httplib::Server& http = *http_;
  auto export_dir = [this, &st]() {
    if (!options_.export_dir.empty()) return options_.export_dir;
    std::lock_guard<std::mutex> lock(st.mutex);
    (void)st.Refresh(false);
    return std::filesystem::path(st.latest_export_dir);
  };

  http.Get("/api/exports", [export_dir](const httplib::Request&, httplib::Response& res) {
    const auto dir = export_dir();
    if (dir.empty()) return SendError(res, 404, "no export folder: the newest capture wrote none");
    json j = {{"files", json::array()}};
    const OutputListing listing = ListExportFiles(dir);
    for (const auto& name : listing.files) {
      std::error_code ec;
      j["files"].push_back({{"name", name}, {"bytes", std::filesystem::file_size(listing.root / name, ec)}});
    }
    SendJson(res, j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  });

  http.Get(R"(/api/exports/(.+))", [export_dir](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1];
    const auto dir = export_dir();
    if (dir.empty()) return SendError(res, 404, "no export folder: the newest capture wrote none");
    // Only names the listing holds: no "..", no absolute path, no symlink can get out.
    const OutputListing listing = ListExportFiles(dir);
    if (!std::binary_search(listing.files.begin(), listing.files.end(), name)) {
      return SendError(res, 404, "no export file \"" + name + "\" (GET /api/exports lists them)");
    }
    auto bytes = ReadFile(listing.root / name);
    if (!bytes.ok()) return SendError(res, 500, bytes.error().message);
    res.set_content(*bytes, ContentType(name));
  });
}

void ShadowServer::RouteCapture() {
  State& st = *state_;
  http_->Post("/api/capture", [this, &st](const httplib::Request& req, httplib::Response& res) {
    if (!options_.token) return SendError(res, 403, "this server is read-only (start serve with --token-file to allow captures)");
    const std::string expected = "Bearer " + *options_.token;
    const std::string given = req.get_header_value("Authorization");
    // Constant-time comparison of the header with the expected value.
    unsigned diff = static_cast<unsigned>(given.size() ^ expected.size());
    for (size_t i = 0; i < expected.size(); ++i)
      diff |= static_cast<unsigned>(static_cast<unsigned char>(i < given.size() ? given[i] : 0) ^
                                    static_cast<unsigned char>(expected[i]));
    if (diff != 0) {
      res.set_header("WWW-Authenticate", "Bearer");
      return SendError(res, 401, "a capture needs Authorization: Bearer <token>");
    }
    if (!st.trigger) return SendError(res, 501, "this server has no camera to capture with (start serve with --plant)");
    std::unique_lock<std::mutex> busy(st.trigger_mutex, std::try_to_lock);
    if (!busy.owns_lock()) return SendError(res, 409, "a capture is already running");
    auto body = st.trigger();
    if (!body.ok()) return SendError(res, 500, body.error().message);
    SendJson(res, *body);
  });
}

void ShadowServer::RouteViewer() {
  httplib::Server& http = *http_;
  http.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(ViewerAsset("index.html"), "text/html; charset=utf-8");
  });
  http.Get(R"(/(viewer\.js|viewer\.css))", [](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1];
    res.set_content(ViewerAsset(name), name.ends_with(".js") ? "text/javascript" : "text/css");
  });
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.body.empty()) {
      const int status = res.status;
      SendError(res, status, status == 404 ? "no such resource: " + req.method + " " + req.path
                                           : "request failed: " + req.method + " " + req.path);
    }
  });
}

Status ShadowServer::Bind() {
  if (options_.port == 0) {
    port_ = http_->bind_to_any_port(options_.host);
  } else {
    port_ = http_->bind_to_port(options_.host, options_.port) ? options_.port : -1;
  }
  if (port_ > 0 && !http_->RaiseBacklog())
    return MakeError(ErrorCode::kIo, "serve: cannot raise the listen backlog on " + options_.host);
  if (port_ <= 0)
    return MakeError(ErrorCode::kIo, "serve: cannot listen on " + options_.host + ":" + std::to_string(options_.port) +
                                         " (address in use or not this machine's)");
  return Status::Ok();
}

Status ShadowServer::Listen() {
  if (!http_->listen_after_bind()) return MakeError(ErrorCode::kIo, "serve: the listening socket failed");
  return Status::Ok();
}

void ShadowServer::Stop() {
  if (!http_) return;
  http_->stop();
  http_->StopGate();
}

}  // namespace plantshadow
