#include "plantshadow/camera/jpeg_image.h"

#include <cstdint>
#include <span>

#include "plantshadow/vision/image_check.h"

namespace plantshadow {

Result<cv::Mat> DecodeJpegImage(std::string_view bytes, bool grey, const std::string& what) {
  const std::span<const std::uint8_t> data(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  auto image = DecodeImage(data, grey, what + " (" + std::to_string(bytes.size()) + " bytes)");
  if (!image.ok()) {
    // The camera's reply, not a file of the user's: a protocol error, with the decoder's reason.
    Error e = image.error();
    e.code = ErrorCode::kProtocol;
    return e;
  }
  return image;
}

}  // namespace plantshadow
