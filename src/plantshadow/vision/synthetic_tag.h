// DrawTagSupersampled: draws a tag bitmap into a grey image through a known
// homography, anti-aliased, for tests, benchmarks and simple synthetic scenes.
//
//   pixel ~ image_from_cell * (qx, qy, 1)^T
// Cell coordinates q: (0, 0) the outer top-left corner of the tag's top-left
// cell, (total_width, total_width) the outer bottom-right corner; cell (c, r)
// covers [c, c+1) x [r, r+1). Pixel coordinates: integer pixel centres (pixel
// (0, 0) covers [-0.5, 0.5)^2), the convention of geometry/bearing.h.
//
// Each output pixel is the mean of supersample x supersample point samples of
// the bitmap (nearest cell) at the sub-pixel centres, so an edge is placed to
// about 1 / (2 * supersample) pixel. Pixels outside the tag keep their value.
// Preconditions (PS_CHECK): image CV_8UC1, bitmap CV_8UC1 and square,
// supersample in [1, 32], image_from_cell invertible.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace plantshadow {

void DrawTagSupersampled(cv::Mat& image, const cv::Mat& tag_bitmap, const Eigen::Matrix3d& image_from_cell,
                         int supersample = 8);

// The homography that maps cell coordinates of a tag of `total_width` cells to
// pixels for a tag whose quad (width_at_border cells) has the given four
// corners, in libapriltag's corner order (vision/apriltag_detector.h).
Eigen::Matrix3d ImageFromCellForQuad(int total_width, int width_at_border,
                                     const Eigen::Matrix<double, 2, 4>& quad_corners_px);

// A 3x3 homography through four point pairs (DLT, exact for four points in
// general position). Precondition: no three points collinear.
Eigen::Matrix3d HomographyFromFourPoints(const Eigen::Matrix<double, 2, 4>& from,
                                         const Eigen::Matrix<double, 2, 4>& to);

}  // namespace plantshadow
