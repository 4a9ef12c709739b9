// DecodeJpegImage: a camera's JPEG reply (snapshot, MJPEG part) as an 8-bit image,
// grey (what detection needs; OpenCV decodes only the luma, which is faster) or
// BGR, through the project's checked decoder (vision/image_check.h DecodeImage):
// the size the JPEG declares is read first and an image over kMaxImagePixels is
// refused before it is decoded; a truncated JPEG (no end-of-image marker after its
// last scan) or one whose decoded size is not the declared one is refused rather
// than decoded to grey padding. Any such reply is a kProtocol error (the camera
// sent it) whose message names `what` ("camera vapix://u@h:80: jpg/image.cgi
// snapshot"), the byte count and what was wrong.
#pragma once

#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "plantshadow/core/error.h"

namespace plantshadow {

Result<cv::Mat> DecodeJpegImage(std::string_view bytes, bool grey, const std::string& what);

}  // namespace plantshadow
