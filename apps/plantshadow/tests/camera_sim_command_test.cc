// Runs the real binaries end to end: `camera-sim` serving paper-line over VAPIX,
// `calibrate zoom` on the virtual camera, a `capture` through vapix:// that the
// camera dies under (the earlier shadow stays, what was measured is kept), and
// `capture --resume` once the camera is back.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

extern char** environ;

namespace plantshadow {
namespace {

namespace fs = std::filesystem;
constexpr const char* kPassword = "cli-camera-pw-3";

using cli_test::Slurp;

// Starts PLANTSHADOW_CLI with `args`, stdout/stderr to files, the password in its environment.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("PLANTSHADOW_CAMERA_PASSWORD=", 0) != 0) env_strings.emplace_back(*e);
  env_strings.push_back(std::string("PLANTSHADOW_CAMERA_PASSWORD=") + kPassword);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_strings = {PLANTSHADOW_CLI};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, PLANTSHADOW_CLI, &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int WaitExit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int RunCli(const std::vector<std::string>& args, const fs::path& dir, std::string* out, std::string* err) {
  const pid_t pid = Spawn(args, dir / "run.out", dir / "run.err");
  if (pid < 0) return -1;
  const int code = WaitExit(pid);
  *out = Slurp(dir / "run.out");
  *err = Slurp(dir / "run.err");
  return code;
}

// Starts `camera-sim` and returns its pid and the port it bound (0 on failure).
std::pair<pid_t, int> StartCameraSim(const fs::path& dir, int port) {
  const fs::path out = dir / "camsim.out";
  const pid_t pid = Spawn({"camera-sim", "--scenario", "paper-line", "--protocol", "vapix", "--listen",
                           "127.0.0.1:" + std::to_string(port), "--user", "op", "--time-scale", "0.05"},
                          out, dir / "camsim.err");
  for (int i = 0; i < 1000 && pid > 0; ++i) {
    const std::string text = Slurp(out);
    const auto at = text.find("on http://127.0.0.1:");
    if (at != std::string::npos && text.find('\n', at) != std::string::npos)
      return {pid, std::stoi(text.substr(at + 20))};
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return {pid, 0};
}

TEST(CameraSimCommand, CaptureThroughVapixSurvivesTheCameraDyingAndResumes) {
  const fs::path dir = fs::temp_directory_path() / ("ps_camsim_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  std::string out, err;
  ASSERT_EQ(RunCli({"scenario", "export", "paper-line"}, dir, &out, &err), 0) << err;
  { std::ofstream(dir / "plant.yaml") << out; }

  // A zoom calibration of the virtual camera gives the profile the captures use.
  ASSERT_EQ(RunCli({"calibrate", "zoom", "--plant", (dir / "plant.yaml").string(), "--camera", "sim:", "--out",
                 (dir / "profile.yaml").string(), "--repeats", "1"},
                dir, &out, &err),
            0)
      << err;
  EXPECT_NE(Slurp(dir / "profile.yaml").find("table"), std::string::npos);
  EXPECT_NE(out.find("zoom calibration of"), std::string::npos) << out;
  EXPECT_NE(out.find("command-to-motion latency of virtual"), std::string::npos) << out;
  EXPECT_NE(Slurp(dir / "profile.yaml").find("motion:\n  start_latency_s: "), std::string::npos);

  // An earlier shadow in the output folder.
  { std::ofstream(dir / "out" / "layout.json") << "earlier\n"; }

  auto [sim, port] = StartCameraSim(dir, 0);
  ASSERT_GT(port, 0) << Slurp(dir / "camsim.err");
  const std::string uri = "vapix://op@127.0.0.1:" + std::to_string(port);
  const pid_t capture = Spawn({"capture", "--plant", (dir / "plant.yaml").string(), "--out", (dir / "out").string(),
                               "--camera", uri, "--profile", (dir / "profile.yaml").string(), "--settle-s", "0",
                               "--quiet"},
                              dir / "capture.out", dir / "capture.err");
  ASSERT_GT(capture, 0);
  const fs::path partial = dir / "out" / "observations.partial.json";
  for (int i = 0; i < 12000 && !fs::exists(partial); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(partial)) << Slurp(dir / "capture.err");
  ::kill(sim, SIGKILL);  // the camera dies during the fine scan
  WaitExit(sim);
  EXPECT_EQ(WaitExit(capture), 1) << "the capture finished before the camera died";
  const std::string failure = Slurp(dir / "capture.err");
  EXPECT_NE(failure.find(uri), std::string::npos) << failure;
  EXPECT_NE(failure.find("fine scan"), std::string::npos) << failure;
  EXPECT_NE(failure.find("plantshadow capture --resume " + (dir / "out").string()), std::string::npos) << failure;
  EXPECT_NE(failure.find("was not changed"), std::string::npos) << failure;
  EXPECT_EQ(Slurp(dir / "out" / "layout.json"), "earlier\n");
  ASSERT_TRUE(fs::exists(partial));
  EXPECT_EQ(Slurp(partial).find(kPassword), std::string::npos) << "the password leaked into the partial capture";
  EXPECT_EQ(failure.find(kPassword), std::string::npos);

  // The camera is back on the same address: the capture continues and completes.
  auto [sim2, port2] = StartCameraSim(dir, port);
  ASSERT_EQ(port2, port) << Slurp(dir / "camsim.err");
  const int resumed = RunCli({"capture", "--resume", (dir / "out").string(), "--settle-s", "0", "--quiet"}, dir, &out, &err);
  ::kill(sim2, SIGTERM);
  WaitExit(sim2);
  ASSERT_EQ(resumed, 0) << err;
  EXPECT_NE(err.find("resuming the capture"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(partial));
  const auto layout = nlohmann::json::parse(Slurp(dir / "out" / "layout.json"), nullptr, false);
  ASSERT_FALSE(layout.is_discarded());
  EXPECT_EQ(layout["facilities"].size(), 8u) << layout.dump().substr(0, 300);
  const std::string observations = Slurp(dir / "out" / "observations.json");
  EXPECT_NE(observations.find(uri), std::string::npos);
  EXPECT_EQ(observations.find(kPassword), std::string::npos);
  fs::remove_all(dir);
}

TEST(CameraSimCommand, RefusesBadArguments) {
  const fs::path dir = fs::temp_directory_path() / ("ps_camsim_args_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string out, err;
  EXPECT_EQ(RunCli({"camera-sim", "--protocol", "vapix"}, dir, &out, &err), 1);
  EXPECT_NE(err.find("exactly one of --scenario or --plant"), std::string::npos) << err;
  EXPECT_EQ(RunCli({"camera-sim", "--scenario", "paper-line", "--listen", "localhost"}, dir, &out, &err), 1);
  EXPECT_NE(err.find("HOST:PORT"), std::string::npos) << err;
  EXPECT_EQ(RunCli({"camera-sim", "--scenario", "paper-line", "--protocol", "rtsp"}, dir, &out, &err), 1);
  EXPECT_EQ(RunCli({"calibrate", "axes", "--scenario", "paper-line", "--camera-pose", "1,2,3", "--out",
                 (dir / "p.yaml").string()},
                dir, &out, &err),
            1);
  EXPECT_NE(err.find("6 numbers"), std::string::npos) << err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace plantshadow
