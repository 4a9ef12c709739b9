// `plantshadow watch (--plant plant.yaml | --scenario NAME) [--every 10m] [--count N]
//  [--out DIR] [--db FILE] [--full-every N] [--mqtt mqtt://HOST:PORT/TOPIC]
//  [--camera URI] [--credentials FILE] [--profile FILE] [--sim-move ID:DX:DY:DYAW_DEG@PASS] [--seed N]`: the living digital shadow
// (watch/watch_loop.h): full captures and verification passes, every capture in
// the history, changes reported, exports rewritten only on change. On the virtual
// camera time is virtual: --every advances its clock and the loop runs as fast as
// the computer. SIGINT/SIGTERM stop it after the pass under way.
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>

#include "capture_options.h"
#include "command.h"
#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/camera/factory/camera_factory.h"
#include "plantshadow/capture/camera_source.h"
#include "plantshadow/capture/capture.h"
#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/log.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/server/mqtt_publisher.h"
#include "plantshadow/watch/watch_loop.h"

namespace plantshadow::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) { g_stop = true; }

// "90", "90s", "10m", "2h" -> seconds.
Result<double> ParseDuration(const std::string& text) {
  const auto bad = MakeError(ErrorCode::kInvalidArgument,
                             "--every \"" + text + "\": expected a duration like 90s, 10m or 2h");
  if (text.empty()) return bad;
  double factor = 1.0;
  std::string number = text;
  switch (text.back()) {
    case 's': number.pop_back(); break;
    case 'm': factor = 60.0; number.pop_back(); break;
    case 'h': factor = 3600.0; number.pop_back(); break;
    default: break;
  }
  try {
    size_t used = 0;
    const double v = std::stod(number, &used);
    if (used != number.size() || !(v > 0.0) || !std::isfinite(v)) return bad;
    return v * factor;
  } catch (const std::exception&) {
    return bad;
  }
}

struct WatchArgs {
  std::string plant, scenario, every = "10m", out, db, mqtt, profile;
  CameraFlags camera;
  int count = 0, full_every = 6;
  std::vector<std::string> moves;
  std::optional<unsigned> seed;
};

// The plant to watch, its text, its model folder and the default history file.
struct WatchedPlant {
  Plant plant;
  std::string yaml;
  std::filesystem::path model_dir, db_path;
};

Result<WatchedPlant> LoadWatchedPlant(const WatchArgs& args) {
  if (args.plant.empty() == args.scenario.empty())
    return MakeError(ErrorCode::kInvalidArgument, "watch: give exactly one of --plant FILE or --scenario NAME");
  WatchedPlant w;
  w.db_path = args.db;
  Result<Plant> plant = MakeError(ErrorCode::kInternal, "unset");
  if (!args.plant.empty()) {
    auto text = ReadFile(args.plant);
    if (!text.ok()) return text.error();
    w.yaml = *text;
    plant = LoadPlantFile(args.plant);
    w.model_dir = std::filesystem::path(args.plant).parent_path();
    if (w.db_path.empty()) w.db_path = HistoryDb::DefaultPathFor(args.plant);
  } else {
    auto text = ScenarioYaml(args.scenario);
    if (!text.ok()) return text.error();
    w.yaml = *text;
    plant = LoadScenario(args.scenario);
    if (w.db_path.empty()) w.db_path = args.scenario + ".history.sqlite";
  }
  if (!plant.ok()) return plant.error();
  w.plant = std::move(*plant);
  return w;
}

// Every pass's camera: the virtual one (seed + pass, --sim-move applied) or the
// real one, opened when its pass is due.
Result<CameraSource> WatchCameras(const Plant& plant, const WatchArgs& args,
                                  const std::optional<CameraProfile>& profile) {
  CameraRequest request = args.camera.ToRequest();
  request.open.seed = args.seed;
  // The profile's measured motion-start latency sets the drivers' wait for a move to begin.
  if (profile) UseCameraProfile(*profile, &request.open);
  for (const auto& m : args.moves) {
    auto move = ParseSimMove(m);
    if (!move.ok()) return move.error();
    request.sim_moves.push_back(*move);
  }
  return MakeCameraSource(plant, request, [] { return g_stop.load(); });
}

// No broker now is fine: messages wait on disk beside the history (mqtt_publisher.h).
Result<std::unique_ptr<MqttPublisher>> ConnectMqtt(const std::string& uri, const std::filesystem::path& db_path) {
  if (uri.empty()) return std::unique_ptr<MqttPublisher>();
  auto mqtt_uri = ParseMqttUri(uri);
  if (!mqtt_uri.ok()) return mqtt_uri.error();
  MqttQueueOptions queue;
  queue.outbox_dir = db_path.string() + ".mqtt-outbox";
  return MqttPublisher::Create(*mqtt_uri, "plantshadow-watch-" + std::to_string(::getpid()), queue);
}

// One line per pass (and the change table), then the layout and changes to MQTT.
void ReportPass(const PassReport& p, bool quiet, MqttPublisher* mqtt) {
  const int changed = p.changes ? p.changes->ChangedCount() : 0;
  std::printf("pass %d %-12s capture #%lld at t=%.0f s: %.1f s camera time, %d changed%s%s%s\n", p.pass,
              ToString(p.kind), static_cast<long long>(p.capture_id), p.started_at_s, p.camera_seconds, changed,
              p.exports_written ? ", exports rewritten" : "", p.fell_back_to_full ? " (full scan: " : "",
              p.fell_back_to_full ? (p.reason + ")").c_str() : "");
  if (p.changes && p.changes->AnyChange() && !quiet) std::printf("%s", ChangeReportTable(*p.changes).c_str());
  std::fflush(stdout);
  if (!mqtt) return;
  Status s = Status::Ok();
  if (!p.changes || changed > 0) s = mqtt->QueueLayout(p.layout_json);
  if (s.ok() && p.changes) s = mqtt->QueueChanges(*p.changes);
  auto flushed = s.ok() ? mqtt->Flush(1.0) : Result<MqttFlushReport>(s.error());
  if (!flushed.ok()) {
    std::fprintf(stderr, "plantshadow: warning: %s\n", flushed.error().message.c_str());
  } else if (flushed->queued > 0) {
    std::fprintf(stderr, "plantshadow: warning: mqtt: %d message(s) wait for the broker %s\n", flushed->queued,
                 flushed->connected ? "(it did not acknowledge)" : "(not connected)");
  }
}

int RunWatch(const WatchArgs& args) {
  const bool quiet = GetLogLevel() >= LogLevel::kError;  // -q: only the per-pass lines
  auto every = ParseDuration(args.every);
  if (!every.ok()) return Fail(every.error().message);
  auto watched = LoadWatchedPlant(args);
  if (!watched.ok()) return Fail(watched.error().message);
  const Plant& plant = watched->plant;
  WatchOptions options;
  if (!args.profile.empty()) {
    auto profile = LoadCameraProfile(args.profile);
    if (!profile.ok()) return Fail(profile.error().message);
    options.capture.profile = *profile;
  }
  auto cameras = WatchCameras(plant, args, options.capture.profile);
  if (!cameras.ok()) return Fail(cameras.error().message);
  auto db = HistoryDb::Open(watched->db_path, HistoryDb::Mode::kReadWrite);
  if (!db.ok()) return Fail(db.error().message);
  auto mqtt = ConnectMqtt(args.mqtt, watched->db_path);
  if (!mqtt.ok()) return Fail(mqtt.error().message);
  auto detector =
      AprilTagDetector::Create(DetectorOptionsFor(plant, options.capture.profile.value_or(DefaultCameraProfile())));
  if (!detector.ok()) return Fail(detector.error().message);
  options.every_s = *every;
  options.count = args.count;
  options.full_scan_every = args.full_every;
  options.out_dir = args.out;
  options.model_dir = watched->model_dir;
  auto loop = WatchLoop::Create(plant, watched->yaml, *db, *detector, *cameras, options);
  if (!loop.ok()) return Fail(loop.error().message);

  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  if (!quiet)
    std::printf("watching %s: a pass every %.0f s (camera clock), history %s%s%s\n", plant.name.c_str(), *every,
                watched->db_path.c_str(), args.out.empty() ? "" : ", exports in ", args.out.c_str());
  std::fflush(stdout);
  int failed = 0;
  const int stored = (*loop)->Run([&](const PassReport& p) { ReportPass(p, quiet, mqtt->get()); },
                                  [&](const Error& e) {
                                    ++failed;
                                    std::fprintf(stderr, "plantshadow: pass failed, nothing stored: %s\n",
                                                 e.message.c_str());
                                  },
                                  [] { return g_stop.load(); });
  if (!quiet) std::printf("%d pass(es) stored, %d failed\n", stored, failed);
  return stored > 0 || failed == 0 ? 0 : 1;
}

RunFn SetupWatch(CLI::App& sub) {
  auto args = std::make_shared<WatchArgs>();
  sub.add_option("--plant", args->plant, "The plant file");
  sub.add_option("--scenario", args->scenario, "A built-in scenario instead of a plant file");
  sub.add_option("--every", args->every, "Time between passes: 90s, 10m, 2h")->capture_default_str();
  sub.add_option("--count", args->count, "Stop after this many passes (0: until SIGINT/SIGTERM)")
      ->capture_default_str();
  sub.add_option("--out", args->out, "Export folder, rewritten only when something changed");
  sub.add_option("--db", args->db, "History database (default: <plant folder>/<stem>.history.sqlite)");
  sub.add_option("--full-every", args->full_every, "Every Nth regular pass is a full capture")->capture_default_str();
  sub.add_option("--mqtt", args->mqtt, "Publish to mqtt://HOST[:PORT]/TOPIC: TOPIC/layout (retained), TOPIC/changes");
  args->camera.AddTo(sub);
  sub.add_option("--profile", args->profile,
                 "Camera profile YAML (plantshadow calibrate): zoom, axis correction, response, motion latency; "
                 "default: the paper's calibration");
  sub.add_option("--seed", args->seed, "Virtual camera: seed of the first pass (pass k uses seed + k)");
  sub.add_option("--sim-move", args->moves,
                 "Virtual camera: move a facility's true pose after pass PASS, ID:DX:DY:DYAW_DEG@PASS (metres, degrees)");
  return [args] { return RunWatch(*args); };
}

}  // namespace

PLANTSHADOW_COMMAND(watch, "watch", "Capture again and again: verification passes, history, changes, MQTT", SetupWatch);

}  // namespace plantshadow::cli
