#include "plantshadow/vision/synthetic_tag.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(SyntheticTagTest, HomographyFromFourPointsIsExact) {
  Eigen::Matrix3d h;
  h << 1.2, 0.1, 30, -0.2, 0.9, 40, 1e-3, -2e-3, 1;
  Eigen::Matrix<double, 2, 4> from, to;
  from << 0, 10, 10, 0, 0, 0, 10, 10;
  for (int i = 0; i < 4; ++i) to.col(i) = (h * from.col(i).homogeneous()).hnormalized();
  EXPECT_TRUE(HomographyFromFourPoints(from, to).isApprox(h, 1e-9));
}

TEST(SyntheticTagTest, AxisAlignedSquareHasExactAreaCoverage) {
  // A 2x2 bitmap black/white, drawn over [10, 14) x [10, 14) in corner
  // coordinates, i.e. pixels 10..13 exactly; pixel 9 and 14 untouched.
  cv::Mat bitmap(2, 2, CV_8UC1, cv::Scalar(0));
  bitmap.at<unsigned char>(0, 1) = 255;
  cv::Mat image(20, 20, CV_8UC1, cv::Scalar(100));
  Eigen::Matrix3d image_from_cell;
  image_from_cell << 2, 0, 9.5, 0, 2, 9.5, 0, 0, 1;  // cell 0 corner at pixel edge 9.5
  DrawTagSupersampled(image, bitmap, image_from_cell, 8);
  EXPECT_EQ(image.at<unsigned char>(9, 9), 100);
  EXPECT_EQ(image.at<unsigned char>(10, 10), 0);
  EXPECT_EQ(image.at<unsigned char>(10, 12), 255);
  EXPECT_EQ(image.at<unsigned char>(13, 13), 0);
  EXPECT_EQ(image.at<unsigned char>(14, 14), 100);
  // Half a pixel shifted: edge pixels are half covered.
  cv::Mat shifted(20, 20, CV_8UC1, cv::Scalar(255));
  image_from_cell(0, 2) = 10.0;
  DrawTagSupersampled(shifted, cv::Mat(2, 2, CV_8UC1, cv::Scalar(0)), image_from_cell, 8);
  EXPECT_NEAR(shifted.at<unsigned char>(12, 10), 127.5, 1.0);  // half covered
  EXPECT_EQ(shifted.at<unsigned char>(12, 11), 0);
  EXPECT_NEAR(shifted.at<unsigned char>(12, 14), 127.5, 1.0);
}

}  // namespace
}  // namespace plantshadow
