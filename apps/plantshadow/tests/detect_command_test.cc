// Runs `plantshadow detect` on rendered tag images and on a broken file.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>

#include "cli_test_util.h"
#include "plantshadow/vision/synthetic_tag.h"
#include "plantshadow/vision/tag_image.h"

namespace plantshadow {
namespace {

using cli_test::CliRun;
using cli_test::RunCli;

class DetectCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("ps_detect_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    // tagStandard52h13 id 42, quad corners known; linear grey levels (detect --response linear).
    cv::Mat image(240, 320, CV_8UC1, cv::Scalar(128));
    corners_ << 110.3, 210.3, 200.1, 120.2,  //
        170.4, 160.2, 70.6, 80.1;
    auto bitmap = RenderTagImage("tagStandard52h13", 42);
    ASSERT_TRUE(bitmap.ok());
    DrawTagSupersampled(image, *bitmap, ImageFromCellForQuad(10, 6, corners_), 8);
    ASSERT_TRUE(cv::imwrite((dir_ / "tag.png").string(), image));
    std::ofstream(dir_ / "broken.png") << "this is not a PNG";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
  Eigen::Matrix<double, 2, 4> corners_;
};

TEST_F(DetectCommandTest, JsonHasTheTagAndItsCorners) {
  const CliRun r = RunCli("detect --json --response linear " + (dir_ / "tag.png").string(), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["width"], 320);
  EXPECT_EQ(j[0]["height"], 240);
  ASSERT_EQ(j[0]["detections"].size(), 1u);
  const auto& d = j[0]["detections"][0];
  EXPECT_EQ(d["id"], 42);
  EXPECT_EQ(d["family"], "tagStandard52h13");
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(static_cast<double>(d["corners"][k][0]), corners_(0, k), 0.1) << k;
    EXPECT_NEAR(static_cast<double>(d["corners"][k][1]), corners_(1, k), 0.1) << k;
  }
  EXPECT_EQ(d["homography"].size(), 3u);
}

TEST_F(DetectCommandTest, TableByDefault) {
  const CliRun r = RunCli("detect " + (dir_ / "tag.png").string(), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 detection(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tagStandard52h13"), std::string::npos);
  EXPECT_NE(r.out.find(" 42 "), std::string::npos);
}

TEST_F(DetectCommandTest, BrokenFileNamedOthersStillProcessed) {
  const CliRun r = RunCli("detect --json " + (dir_ / "broken.png").string() + " " + (dir_ / "missing.png").string() +
                           " " + (dir_ / "tag.png").string(),
                       dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("broken.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing.png"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["detections"][0]["id"], 42);
}

TEST_F(DetectCommandTest, BadOptionsFail) {
  EXPECT_EQ(RunCli("detect --bits 9 " + (dir_ / "tag.png").string(), dir_).exit_code, 1);
  EXPECT_EQ(RunCli("detect --family tagNope " + (dir_ / "tag.png").string(), dir_).exit_code, 1);
  EXPECT_EQ(RunCli("detect --response sRGB " + (dir_ / "tag.png").string(), dir_).exit_code, 1);
}

}  // namespace
}  // namespace plantshadow
