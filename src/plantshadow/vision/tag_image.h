// RenderTagImage: the printed bitmap of one AprilTag, one pixel per cell.
//
// Contract:
// - Returns a total_width x total_width CV_8UC1 image, 0 black, 255 white,
//   row 0 the top of the tag read upright (the orientation of the images in
//   AprilRobotics' apriltag-imgs and of libapriltag's apriltag_to_image).
// - Cells (TagFamily layout, vision/tag_family.h):
//     the quad ring (width_at_border cells across) is black, with a white ring
//     one cell outside it; for a reversed_border family the quad ring is white
//     with a black ring outside it;
//     data cells are white where the code's bit is 1;
//     cells outside those rings that carry no data (the corners of the
//     tagCircle families) are white, as on paper.
//   This is libapriltag 3.3's apriltag_to_image, except that it leaves those
//   no-data corner cells black; it is rewritten here because Debian's
//   libapriltag does not export image_u8_destroy to free its result.
// - Errors: unknown family (kNotFound), id outside [0, num_codes) (kInvalidArgument).
// - To print or render a tag at S pixels per cell, scale with nearest neighbour
//   (cv::INTER_NEAREST); the detected quad is then width_at_border * S pixels.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "plantshadow/core/error.h"
#include "plantshadow/vision/tag_family.h"

namespace plantshadow {

Result<cv::Mat> RenderTagImage(const std::string& family, int id);
// The same with a family already created (no allocation of family tables).
Result<cv::Mat> RenderTagImage(const TagFamily& family, int id);

}  // namespace plantshadow
