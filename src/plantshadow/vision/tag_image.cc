#include "plantshadow/vision/tag_image.h"

#include <algorithm>
#include <cstdlib>

namespace plantshadow {

Result<cv::Mat> RenderTagImage(const TagFamily& family, int id) {
  const TagFamilyLayout& layout = family.layout();
  if (id < 0 || id >= layout.num_codes) {
    return MakeError(ErrorCode::kInvalidArgument, "tag id " + std::to_string(id) + " is outside family " +
                                                      layout.name + " (ids 0.." +
                                                      std::to_string(layout.num_codes - 1) + ")");
  }
  const int n = layout.total_width;
  const int border_start = (n - layout.width_at_border) / 2;
  const int border_end = border_start + layout.width_at_border - 1;  // inclusive
  // Ring index of a cell: 0 on the quad ring, -1 one ring inside, +1 one outside.
  auto ring = [&](int col, int row) {
    const int dx = std::max(border_start - col, col - border_end);
    const int dy = std::max(border_start - row, row - border_end);
    return std::max(dx, dy) + 1;  // 1 on the quad ring itself, <= 0 inside
  };
  const unsigned char quad_ring = layout.reversed_border ? 255 : 0;
  const unsigned char outer_ring = layout.reversed_border ? 0 : 255;
  cv::Mat image(n, n, CV_8UC1, cv::Scalar(0));
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      const int r = ring(col, row);
      unsigned char v = 0;  // interior cells without data stay black (libapriltag)
      if (r == 1) v = quad_ring;
      if (r == 2) v = outer_ring;
      if (r > 2) v = 255;  // no-data corner cells: paper
      image.at<unsigned char>(row, col) = v;
    }
  }
  const std::uint64_t code = family.code(id);
  const auto& cells = family.data_cells();
  const int nbits = layout.num_bits;
  for (int i = 0; i < nbits; ++i) {
    const bool white = ((code >> (nbits - 1 - i)) & 1u) != 0;
    image.at<unsigned char>(cells[i].row, cells[i].column) = white ? 255 : 0;
  }
  return image;
}

Result<cv::Mat> RenderTagImage(const std::string& family, int id) {
  auto f = TagFamily::Create(family);
  if (!f.ok()) return f.error();
  return RenderTagImage(*f, id);
}

}  // namespace plantshadow
