#include "plantshadow/vision/synthetic_tag.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "plantshadow/core/error.h"

namespace plantshadow {

void DrawTagSupersampled(cv::Mat& image, const cv::Mat& tag_bitmap, const Eigen::Matrix3d& image_from_cell,
                         int supersample) {
  PS_CHECK(image.type() == CV_8UC1, "DrawTagSupersampled needs an 8-bit grey image");
  PS_CHECK(tag_bitmap.type() == CV_8UC1 && tag_bitmap.rows == tag_bitmap.cols && tag_bitmap.rows > 0,
           "DrawTagSupersampled needs a square 8-bit bitmap");
  PS_CHECK(supersample >= 1 && supersample <= 32, "supersample must be in [1, 32]");
  PS_CHECK(std::abs(image_from_cell.determinant()) > 1e-12, "image_from_cell must be invertible");
  const double n = tag_bitmap.cols;
  // Bounding box of the tag in the image, one pixel of margin, clipped.
  double x_min = 1e300, y_min = 1e300, x_max = -1e300, y_max = -1e300;
  for (double qx : {0.0, n}) {
    for (double qy : {0.0, n}) {
      const Eigen::Vector3d p = image_from_cell * Eigen::Vector3d(qx, qy, 1.0);
      PS_CHECK(p.z() > 0, "tag crosses the horizon of the homography");
      x_min = std::min(x_min, p.x() / p.z());
      x_max = std::max(x_max, p.x() / p.z());
      y_min = std::min(y_min, p.y() / p.z());
      y_max = std::max(y_max, p.y() / p.z());
    }
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(x_min)) - 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(y_min)) - 1);
  const int x1 = std::min(image.cols, static_cast<int>(std::ceil(x_max)) + 2);
  const int y1 = std::min(image.rows, static_cast<int>(std::ceil(y_max)) + 2);
  if (x1 <= x0 || y1 <= y0) return;
  const int s = supersample;
  cv::Mat roi = image(cv::Rect(x0, y0, x1 - x0, y1 - y0));
  cv::Mat high;
  cv::resize(roi, high, cv::Size(roi.cols * s, roi.rows * s), 0, 0, cv::INTER_NEAREST);
  // Sub-pixel sample (X, Y) of the high-resolution ROI sits at image pixel
  // x = x0 + (X + 0.5) / s - 0.5; bitmap pixel index (integer centres) = q - 0.5.
  Eigen::Matrix3d image_from_high;
  image_from_high << 1.0 / s, 0, x0 + 0.5 / s - 0.5, 0, 1.0 / s, y0 + 0.5 / s - 0.5, 0, 0, 1;
  Eigen::Matrix3d bitmap_from_cell;
  bitmap_from_cell << 1, 0, -0.5, 0, 1, -0.5, 0, 0, 1;
  const Eigen::Matrix3d bitmap_from_high = bitmap_from_cell * image_from_cell.inverse() * image_from_high;
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = bitmap_from_high(r, c);
  }
  cv::warpPerspective(tag_bitmap, high, m, high.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP,
                      cv::BORDER_TRANSPARENT);
  cv::resize(high, roi, roi.size(), 0, 0, cv::INTER_AREA);
}

Eigen::Matrix3d HomographyFromFourPoints(const Eigen::Matrix<double, 2, 4>& from,
                                         const Eigen::Matrix<double, 2, 4>& to) {
  // h33 = 1: 8 linear equations (Hartley & Zisserman, Multiple View Geometry, 4.1).
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i) {
    const double x = from(0, i), y = from(1, i), u = to(0, i), v = to(1, i);
    a.row(2 * i) << x, y, 1, 0, 0, 0, -u * x, -u * y;
    a.row(2 * i + 1) << 0, 0, 0, x, y, 1, -v * x, -v * y;
    b(2 * i) = u;
    b(2 * i + 1) = v;
  }
  Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(a);
  PS_CHECK(lu.isInvertible(), "four points in degenerate position");
  const Eigen::Matrix<double, 8, 1> h = lu.solve(b);
  Eigen::Matrix3d result;
  result << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return result;
}

Eigen::Matrix3d ImageFromCellForQuad(int total_width, int width_at_border,
                                     const Eigen::Matrix<double, 2, 4>& quad_corners_px) {
  // libapriltag's corner order in cell coordinates (row down): the ideal
  // (-1,+1), (+1,+1), (+1,-1), (-1,-1), with ideal y along the bitmap's rows.
  const double b0 = (total_width - width_at_border) / 2;
  const double b1 = b0 + width_at_border;
  Eigen::Matrix<double, 2, 4> cells;
  cells << b0, b1, b1, b0,  //
      b1, b1, b0, b0;
  return HomographyFromFourPoints(cells, quad_corners_px);
}

}  // namespace plantshadow
