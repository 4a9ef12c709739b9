// `plantshadow camera-sim`: serves the virtual camera of a plant over VAPIX or
// ONVIF on HTTP (camera/emulator/camera_emulator.h), for the real drivers and
// third-party clients. Listens on loopback unless --listen names another address.
// With --user, the password comes from the one credentials path of every command
// (LoadCameraPassword: the environment variable, else --credentials FILE), never
// from the command line.
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "command.h"
#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/core/listen_address.h"
#include "plantshadow/camera/emulator/camera_emulator.h"
#include "plantshadow/camera/emulator/personality.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scenarios.h"


namespace plantshadow::cli {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

struct CameraSimArgs {
  std::string scenario;
  std::string plant_file;
  std::string protocol = "vapix";
  std::string personality;
  std::string listen = "127.0.0.1:8080";
  std::string user;
  std::string credentials_file;
  double time_scale = 1.0;
  double latency_ms = 0;
  int drop_stream_after = 0;
  int fail_every = 0;
  int truncate_snapshot_every = 0;
  double fps = 25;
};

RunFn SetupCameraSim(CLI::App& sub) {
  auto args = std::make_shared<CameraSimArgs>();
  sub.add_option("--scenario", args->scenario, "Built-in scenario whose virtual camera is served");
  sub.add_option("--plant", args->plant_file, "Plant file (with a simulation section) whose virtual camera is served");
  sub.add_option("--protocol", args->protocol, "vapix or onvif")->capture_default_str();
  sub.add_option("--personality", args->personality,
                 "Behave like a real camera (camera/emulator/personality.h): axis-m5525e-vapix, axis-onvif, "
                 "generic-onvif, strict-onvif, digest-onvif, or blocking (the default); sets the protocol");
  sub.add_option("--listen", args->listen, "HOST:PORT (loopback by default)")->capture_default_str();
  sub.add_option("--user", args->user,
                 std::string("Require this user (password from ") + kCameraPasswordEnv + " or --credentials)");
  sub.add_option("--credentials", args->credentials_file,
                 "File (mode 0600) whose first line is the password, if the environment has none");
  sub.add_option("--time-scale", args->time_scale, "Wall seconds per simulated camera second of a move")
      ->capture_default_str();
  sub.add_option("--latency-ms", args->latency_ms, "Added latency per request")->capture_default_str();
  sub.add_option("--drop-stream-after", args->drop_stream_after, "Drop each MJPEG connection after N frames (0 never)");
  sub.add_option("--fail-every", args->fail_every, "Answer every Nth request with HTTP 500 (0 never)");
  sub.add_option("--truncate-snapshot-every", args->truncate_snapshot_every,
                 "Cut every Nth snapshot JPEG to half its bytes (0 never)");
  sub.add_option("--fps", args->fps, "MJPEG stream frame rate")->capture_default_str();
  return [args]() -> int {
    if (args->scenario.empty() == args->plant_file.empty()) return Fail("camera-sim: give exactly one of --scenario or --plant");
    auto plant = args->scenario.empty() ? LoadPlantFile(args->plant_file) : LoadScenario(args->scenario);
    if (!plant.ok()) return Fail(plant.error().ToString());
    auto camera = SimPtzCamera::Create(*plant);
    if (!camera.ok()) return Fail(camera.error().ToString());
    auto protocol = ParseEmulatorProtocol(args->protocol);
    if (!protocol.ok()) return Fail(protocol.error().ToString());
    CameraEmulatorOptions options;
    options.protocol = *protocol;
    if (!args->personality.empty()) {
      auto personality = FindPersonality(args->personality);
      if (!personality.ok()) return Fail(personality.error().ToString());
      options.behaviour = personality->behaviour;
      if (args->personality != "blocking") {
        options.protocol = personality->onvif ? CameraEmulatorOptions::Protocol::kOnvif
                                              : CameraEmulatorOptions::Protocol::kVapix;
        args->protocol = personality->onvif ? "onvif" : "vapix";
      }
    }
    auto listen = ParseListenAddress(args->listen, "--listen");
    if (!listen.ok()) return Fail(listen.error().message);
    options.host = listen->host;
    options.port = listen->port;
    options.time_scale = args->time_scale;
    options.latency_ms = args->latency_ms;
    options.drop_stream_after = args->drop_stream_after;
    options.fail_every = args->fail_every;
    options.truncate_snapshot_every = args->truncate_snapshot_every;
    options.stream_fps = args->fps;
    options.user = args->user;
    if (!args->user.empty()) {
      std::optional<std::filesystem::path> file;
      if (!args->credentials_file.empty()) file = args->credentials_file;
      auto password = LoadCameraPassword(file);
      if (!password.ok()) return Fail("camera-sim --user " + args->user + ": " + password.error().ToString());
      options.password = *password;
    }
    auto emulator = CameraEmulator::Start(**camera, options);
    if (!emulator.ok()) return Fail(emulator.error().ToString());
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    // One line on stdout that scripts can read: the address actually bound.
    std::cout << "camera-sim: serving " << (*camera)->Describe() << " over " << args->protocol << " on http://"
              << (*emulator)->host() << ":" << (*emulator)->port() << std::endl;
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const CameraEmulator::Stats stats = (*emulator)->stats();
    (*emulator)->Stop();
    std::cerr << "camera-sim: " << stats.requests << " requests, " << stats.moves << " moves, "
              << stats.camera_time_s << " s of camera time simulated\n";
    return 0;
  };
}

}  // namespace

PLANTSHADOW_COMMAND(camera_sim, "camera-sim", "Serve the virtual camera over VAPIX or ONVIF (protocol emulator)",
                    SetupCameraSim);

}  // namespace plantshadow::cli
