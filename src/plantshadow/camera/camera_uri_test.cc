#include "plantshadow/camera/camera_uri.h"

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(CameraUriTest, Sim) {
  auto u = ParseCameraUri("sim:");
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(u->scheme, CameraUri::Scheme::kSim);
  EXPECT_EQ(u->sim_spec, "");
  EXPECT_EQ(ParseCameraUri("sim:demo")->sim_spec, "demo");
  EXPECT_EQ(u->ToString(), "sim:");
}

TEST(CameraUriTest, VapixDefaultsAndPort) {
  auto u = ParseCameraUri("vapix://root@192.168.0.90");
  ASSERT_TRUE(u.ok()) << u.error().ToString();
  EXPECT_EQ(u->scheme, CameraUri::Scheme::kVapix);
  EXPECT_EQ(u->user, "root");
  EXPECT_EQ(u->host, "192.168.0.90");
  EXPECT_EQ(u->port, 80);
  EXPECT_EQ(u->path, "");
  auto p = ParseCameraUri("vapix://op@cam-3.plant.local:8080");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->host, "cam-3.plant.local");
  EXPECT_EQ(p->port, 8080);
  EXPECT_EQ(p->ToString(), "vapix://op@cam-3.plant.local:8080");
  auto v6 = ParseCameraUri("vapix://op@[::1]:8081");
  ASSERT_TRUE(v6.ok()) << v6.error().ToString();
  EXPECT_EQ(v6->host, "::1");
  EXPECT_EQ(v6->port, 8081);
  EXPECT_EQ(v6->ToString(), "vapix://op@[::1]:8081");
}

TEST(CameraUriTest, OnvifPath) {
  auto u = ParseCameraUri("onvif://admin@10.0.0.5");
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(u->scheme, CameraUri::Scheme::kOnvif);
  EXPECT_EQ(u->path, "/onvif/device_service");
  EXPECT_EQ(u->port, 80);
  auto p = ParseCameraUri("onvif://admin@10.0.0.5:8000/onvif/ptz");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->port, 8000);
  EXPECT_EQ(p->path, "/onvif/ptz");
  EXPECT_EQ(p->ToString(), "onvif://admin@10.0.0.5:8000/onvif/ptz");
}

TEST(CameraUriTest, PasswordIsRefusedAndNotEchoed) {
  auto u = ParseCameraUri("vapix://root:s3cret@192.168.0.90");
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(u.error().message.find("PLANTSHADOW_CAMERA_PASSWORD"), std::string::npos);
  EXPECT_NE(u.error().message.find("credentials file"), std::string::npos);
  EXPECT_EQ(u.error().message.find("s3cret"), std::string::npos) << u.error().message;
  EXPECT_FALSE(ParseCameraUri("onvif://a:b@h").ok());
}

TEST(CameraUriTest, Malformed) {
  for (const char* bad : {"", "http://root@h", "vapix://h", "vapix://@h", "vapix://root@", "vapix://root@h:",
                          "vapix://root@h:0", "vapix://root@h:65536", "vapix://root@h:80x",
                          "vapix://root@h/axis-cgi", "vapix://root@[::1", "vapix://root@h^st",
                          "onvif://root@h/a?b", "vapix://a@b@h", "sim"}) {
    auto u = ParseCameraUri(bad);
    EXPECT_FALSE(u.ok()) << bad;
    if (!u.ok()) {
      EXPECT_EQ(u.error().code, ErrorCode::kInvalidArgument) << bad;
    }
  }
  auto u = ParseCameraUri("vapix://root@h:99999");
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.error().message.find("1..65535"), std::string::npos);
}

class PasswordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv(kCameraPasswordEnv);
    dir_ = std::filesystem::temp_directory_path() / ("ps_cred_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    unsetenv(kCameraPasswordEnv);
    std::filesystem::remove_all(dir_);
  }
  std::filesystem::path Write(const std::string& name, const std::string& text, mode_t mode) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    ::chmod(p.c_str(), mode);
    return p;
  }
  std::filesystem::path dir_;
};

TEST_F(PasswordTest, EnvironmentFirst) {
  setenv(kCameraPasswordEnv, "from-env", 1);
  const auto file = Write("c", "from-file\n", 0600);
  EXPECT_EQ(LoadCameraPassword(file).value(), "from-env");
  EXPECT_EQ(LoadCameraPassword(std::nullopt).value(), "from-env");
}

TEST_F(PasswordTest, FileWithStrictMode) {
  EXPECT_EQ(LoadCameraPassword(Write("a", "pw one\r\nignored\n", 0600)).value(), "pw one");
  EXPECT_EQ(LoadCameraPassword(Write("b", "pw", 0400)).value(), "pw");
}

TEST_F(PasswordTest, RefusesOpenFilesAndMissingSources) {
  auto open = LoadCameraPassword(Write("g", "pw\n", 0640));
  ASSERT_FALSE(open.ok());
  EXPECT_EQ(open.error().code, ErrorCode::kAuth);
  EXPECT_NE(open.error().message.find("0640"), std::string::npos) << open.error().message;
  EXPECT_NE(open.error().message.find("chmod 600"), std::string::npos);
  EXPECT_FALSE(LoadCameraPassword(Write("o", "pw\n", 0604)).ok());
  EXPECT_FALSE(LoadCameraPassword(Write("e", "\n", 0600)).ok());
  auto missing = LoadCameraPassword(dir_ / "missing");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  auto none = LoadCameraPassword(std::nullopt);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, ErrorCode::kAuth);
  EXPECT_NE(none.error().message.find(kCameraPasswordEnv), std::string::npos);
  setenv(kCameraPasswordEnv, "", 1);  // empty counts as unset
  EXPECT_FALSE(LoadCameraPassword(std::nullopt).ok());
}

}  // namespace
}  // namespace plantshadow
