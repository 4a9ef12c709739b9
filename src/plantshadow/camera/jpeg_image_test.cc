#include "plantshadow/camera/jpeg_image.h"

#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace plantshadow {
namespace {

TEST(DecodeJpegImage, DecodesGreyAndColourAndRefusesOtherBytes) {
  cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(30, 120, 200));
  std::vector<unsigned char> bytes;
  ASSERT_TRUE(cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 95}));
  const std::string jpeg(bytes.begin(), bytes.end());
  auto grey = DecodeJpegImage(jpeg, true, "test");
  ASSERT_TRUE(grey.ok()) << grey.error().ToString();
  EXPECT_EQ(grey->channels(), 1);
  EXPECT_EQ(grey->size(), bgr.size());
  // Luma of (B, G, R) = (30, 120, 200): 0.114 B + 0.587 G + 0.299 R = 133.6.
  EXPECT_NEAR(cv::mean(*grey)[0], 133.6, 2.0);
  auto colour = DecodeJpegImage(jpeg, false, "test");
  ASSERT_TRUE(colour.ok());
  EXPECT_EQ(colour->channels(), 3);
  EXPECT_NEAR(cv::mean(*colour)[2], 200, 3.0);
  for (const std::string& bad : {std::string(), std::string("Error: no image\n"), jpeg.substr(0, 20)}) {
    auto refused = DecodeJpegImage(bad, true, "camera x: snapshot");
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().code, ErrorCode::kProtocol);
    EXPECT_EQ(refused.error().message.rfind("camera x: snapshot (" + std::to_string(bad.size()) + " bytes): ", 0), 0u)
        << refused.error().message;
  }
}

// The checks of vision/image_check.h DecodeImage: a JPEG cut short (it would decode
// to grey padding) and one declaring more pixels than any camera has are refused.
TEST(DecodeJpegImage, RefusesTruncatedAndOversizedJpegs) {
  cv::Mat grey(120, 160, CV_8UC1);
  cv::randu(grey, 0, 255);
  std::vector<unsigned char> bytes;
  ASSERT_TRUE(cv::imencode(".jpg", grey, bytes, {cv::IMWRITE_JPEG_QUALITY, 90}));
  const std::string jpeg(bytes.begin(), bytes.end());
  ASSERT_TRUE(DecodeJpegImage(jpeg, true, "whole").ok());
  auto cut = DecodeJpegImage(jpeg.substr(0, jpeg.size() / 2), true, "camera x: snapshot");
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().code, ErrorCode::kProtocol);
  EXPECT_NE(cut.error().message.find("camera x: snapshot (" + std::to_string(jpeg.size() / 2) + " bytes)"),
            std::string::npos)
      << cut.error().message;
  // The SOF0 frame header's height and width (big-endian) patched to 30000 x 32767.
  std::string huge = jpeg;
  const std::size_t sof = huge.find("\xff\xc0");
  ASSERT_NE(sof, std::string::npos);
  huge[sof + 5] = static_cast<char>(0x75);
  huge[sof + 6] = static_cast<char>(0x30);
  huge[sof + 7] = static_cast<char>(0x7f);
  huge[sof + 8] = static_cast<char>(0xff);
  auto oversized = DecodeJpegImage(huge, true, "camera x: snapshot");
  ASSERT_FALSE(oversized.ok());
  EXPECT_EQ(oversized.error().code, ErrorCode::kProtocol);
  EXPECT_NE(oversized.error().message.find("refused before decoding"), std::string::npos) << oversized.error().message;
}

}  // namespace
}  // namespace plantshadow
