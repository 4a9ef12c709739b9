// Runs `plantshadow watch`, `history` and `serve` as a user would: the real binary.
// The kill -9 test (issue 8): a watch killed in the middle of a capture leaves the
// history consistent, and the last good layout is what serve answers.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/history/history_db.h"
#include "plantshadow/testing/mqtt_test_util.h"
#include "plantshadow/server/shadow_server.h"

// Last: <resolv.h> (pulled in by httplib.h) defines the macro _res, a parameter name in Eigen.
#include <httplib.h>

namespace plantshadow {
namespace {

namespace fs = std::filesystem;

using cli_test::CliRun;
using cli_test::RunCli;
using cli_test::Slurp;

class WatchCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ps_watch_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(WatchCommandTest, KillNineMidCaptureLeavesTheHistoryConsistentAndServed) {
  const fs::path db = dir_ / "h.sqlite";
  const fs::path out = dir_ / "out";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = (dir_ / "watch.log").string();
    ::freopen(log.c_str(), "w", stdout);
    ::freopen(log.c_str(), "a", stderr);
    ::execl(PLANTSHADOW_CLI, "plantshadow", "watch", "--scenario", "paper-line", "--every", "1m", "--count", "1000",
            "--full-every", "2", "--sim-move", "F2:0.5:0:0@0", "--db", db.c_str(), "--out", out.c_str(), "--quiet",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until two captures are stored (the second one found the move), then kill
  // at a random moment of a later capture.
  std::int64_t stored = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (stored < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!fs::exists(db)) continue;
    auto h = HistoryDb::Open(db, HistoryDb::Mode::kReadOnly);
    if (!h.ok()) continue;
    auto id = h->LatestCaptureId();
    if (id.ok() && id->has_value()) stored = **id;
  }
  ASSERT_GE(stored, 2) << Slurp(dir_ / "watch.log");
  std::mt19937 rng(20261212u);
  std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(200, 2500)(rng)));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "watch ended before the kill: " << Slurp(dir_ / "watch.log");

  // The database: consistent, every capture whole.
  {
    auto h = HistoryDb::Open(db, HistoryDb::Mode::kReadWrite);  // recovers the WAL
    ASSERT_TRUE(h.ok()) << h.error().ToString();
    EXPECT_TRUE(h->CheckIntegrity().ok());
    auto list = h->ListCaptures();
    ASSERT_TRUE(list.ok());
    ASSERT_GE(list->size(), 2u);
    for (const auto& r : *list) {
      auto c = h->GetCapture(r.id);
      ASSERT_TRUE(c.ok()) << c.error().ToString();
      auto shadow = ShadowFromJson(c->layout_json, "capture " + std::to_string(r.id));
      ASSERT_TRUE(shadow.ok()) << shadow.error().ToString();
      EXPECT_EQ(shadow->facilities.size(), static_cast<size_t>(r.facilities_total));
      EXPECT_FALSE(c->report_json.empty());
    }
    // The export folder is one whole set (the layout parses).
    auto exported = ShadowFromJson(Slurp(out / "layout.json"), (out / "layout.json").string());
    EXPECT_TRUE(exported.ok()) << exported.error().ToString();
  }
  // serve answers the newest stored layout.
  auto h = HistoryDb::Open(db, HistoryDb::Mode::kReadOnly);
  ASSERT_TRUE(h.ok());
  const std::int64_t latest = **h->LatestCaptureId();
  const std::string expected = h->GetCapture(latest)->layout_json;
  ServeOptions options;
  options.port = 0;
  auto server = ShadowServer::Create(db, options);
  ASSERT_TRUE(server.ok()) << server.error().ToString();
  ASSERT_TRUE((*server)->Bind().ok());
  std::thread t([&] { (void)(*server)->Listen(); });
  httplib::Client client("127.0.0.1", (*server)->port());
  auto res = client.Get("/api/layout");
  (*server)->Stop();
  t.join();
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->body, expected);
  EXPECT_EQ(res->get_header_value("X-Capture-Id"), std::to_string(latest));

  // The CLI reads the same history: list, show, diff (capture 2 found the move).
  auto list = RunCli("history list --db " + db.string(), dir_);
  EXPECT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("capture(s) in"), std::string::npos) << list.out;
  auto show = RunCli("history show 2 --db " + db.string(), dir_);
  EXPECT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NE(show.out.find("layout.json"), std::string::npos) << show.out;
  auto diff = RunCli("history diff 1 2 --db " + db.string() + " --out " + (dir_ / "changes.json").string(), dir_);
  EXPECT_EQ(diff.exit_code, 0) << diff.err;
  EXPECT_NE(diff.out.find("F2"), std::string::npos) << diff.out;
  const auto changes = nlohmann::json::parse(Slurp(dir_ / "changes.json"));
  EXPECT_EQ(changes["changed"], 1) << changes.dump(2);
  auto bad = RunCli("history show 99999 --db " + db.string(), dir_);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("no capture with id 99999"), std::string::npos) << bad.err;
}

// watch --mqtt against a real broker: the layout retained, F2's move as an event.
TEST_F(WatchCommandTest, PublishesLayoutAndChangesOverMqtt) {
  ASSERT_TRUE(fs::exists("/usr/sbin/mosquitto")) << "the Debian package mosquitto is needed (scripts/install-deps.sh)";
  testing::Broker broker(dir_);
  testing::Subscriber early(broker.port(), "ps/hall/#");
  ASSERT_TRUE(early.WaitSubscribed(10.0)) << "the broker did not come up";
  const fs::path db = dir_ / "h.sqlite";
  auto watch = RunCli("watch --scenario paper-line --count 2 --quiet --sim-move F2:0.5:0:0@0 --db " + db.string() +
                          " --mqtt mqtt://127.0.0.1:" + std::to_string(broker.port()) + "/ps/hall",
                      dir_);
  ASSERT_EQ(watch.exit_code, 0) << watch.out << watch.err;
  // Pass 0: its layout; pass 1: the changed layout and one event (F2 moved).
  ASSERT_TRUE(early.WaitFor(3, 10.0)) << early.messages.size();
  auto h = HistoryDb::Open(db, HistoryDb::Mode::kReadOnly);
  ASSERT_TRUE(h.ok());
  const std::string newest = h->GetCapture(**h->LatestCaptureId())->layout_json;
  {
    std::lock_guard<std::mutex> lock(early.mutex);
    ASSERT_EQ(early.messages.size(), 3u);
    EXPECT_EQ(early.messages[0].topic, "ps/hall/layout");
    EXPECT_EQ(early.messages[1].topic, "ps/hall/layout");
    EXPECT_EQ(early.messages[1].payload, newest);
    EXPECT_EQ(early.messages[2].topic, "ps/hall/changes");
    const auto event = nlohmann::json::parse(early.messages[2].payload);
    EXPECT_EQ(event["facility"], "F2");
    EXPECT_EQ(event["change"], "moved");
  }
  testing::Subscriber late(broker.port(), "ps/hall/#");
  ASSERT_TRUE(late.WaitFor(1, 10.0));
  std::lock_guard<std::mutex> lock(late.mutex);
  EXPECT_EQ(late.messages[0].topic, "ps/hall/layout");
  EXPECT_TRUE(late.messages[0].retained);
  EXPECT_EQ(late.messages[0].payload, newest);
}

TEST_F(WatchCommandTest, CorruptDatabaseIsRefusedAndLeftAlone) {
  const fs::path db = dir_ / "corrupt.sqlite";
  std::ofstream(db) << "garbage, not SQLite\n";
  const std::string before = Slurp(db);
  auto list = RunCli("history list --db " + db.string(), dir_);
  EXPECT_EQ(list.exit_code, 1);
  EXPECT_NE(list.err.find("not a plantshadow history database"), std::string::npos) << list.err;
  auto watch = RunCli("watch --scenario paper-line --count 1 --quiet --db " + db.string(), dir_);
  EXPECT_EQ(watch.exit_code, 1);
  EXPECT_NE(watch.err.find("not a plantshadow history database"), std::string::npos) << watch.err;
  auto serve = RunCli("serve --listen 127.0.0.1:0 --db " + db.string(), dir_);
  EXPECT_EQ(serve.exit_code, 1);
  EXPECT_EQ(Slurp(db), before);
}

TEST_F(WatchCommandTest, BadArgumentsAreErrors) {
  auto every = RunCli("watch --scenario paper-line --every 10x --db " + (dir_ / "h.sqlite").string(), dir_);
  EXPECT_EQ(every.exit_code, 1);
  EXPECT_NE(every.err.find("--every"), std::string::npos) << every.err;
  auto move = RunCli("watch --scenario paper-line --sim-move F99:1:0:0 --db " + (dir_ / "h.sqlite").string(), dir_);
  EXPECT_EQ(move.exit_code, 1);
  EXPECT_NE(move.err.find("F99"), std::string::npos) << move.err;
  auto mqtt = RunCli("watch --scenario paper-line --mqtt http://x/t --db " + (dir_ / "h.sqlite").string(), dir_);
  EXPECT_EQ(mqtt.exit_code, 1);
  EXPECT_NE(mqtt.err.find("mqtt://"), std::string::npos) << mqtt.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// --profile: a calibrated profile (here the default with a measured motion-start
// latency) is taken; a broken one is refused with its file and field named, and
// nothing is stored.
TEST_F(WatchCommandTest, TakesACameraProfileAndRefusesABrokenOne) {
  CameraProfile profile = DefaultCameraProfile();
  profile.motion_start_latency_s = 0.3;
  ASSERT_TRUE(SaveCameraProfile(dir_ / "profile.yaml", profile).ok());
  const fs::path db = dir_ / "h.sqlite";
  auto good = RunCli("watch --scenario paper-line --count 1 --quiet --profile " + (dir_ / "profile.yaml").string() +
                         " --db " + db.string(),
                     dir_);
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_NE(good.out.find("pass 0 full"), std::string::npos) << good.out;
  std::ofstream(dir_ / "broken.yaml") << Slurp(dir_ / "profile.yaml") << "response: gamma -3\n";
  const fs::path db2 = dir_ / "h2.sqlite";
  auto broken = RunCli("watch --scenario paper-line --count 1 --quiet --profile " + (dir_ / "broken.yaml").string() +
                           " --db " + db2.string(),
                       dir_);
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.err.find("broken.yaml"), std::string::npos) << broken.err;
  EXPECT_NE(broken.err.find("response"), std::string::npos) << broken.err;
  EXPECT_FALSE(fs::exists(db2));
}

}  // namespace
}  // namespace plantshadow
