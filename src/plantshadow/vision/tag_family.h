// TagFamily: one libapriltag tag family (codes and cell layout), by name.
//
// Contract:
// - The registry holds every family Debian's libapriltag 3.3 ships:
//   tag16h5, tag25h9, tag36h10, tag36h11, tagCircle21h7, tagCircle49h12,
//   tagCustom48h12, tagStandard41h12, tagStandard52h13. An unknown name is a
//   kNotFound error that lists them.
// - Layout in cells (AprilTag 3, Krogius et al., IROS 2019, "Flexible Layouts
//   for Fiducial Tags"): the tag is total_width x total_width cells; the
//   detected quad (corners, homography) is the width_at_border x width_at_border
//   square centred in it. Without reversed_border the quad is a black ring
//   with a white ring outside it (tag36h11: the 8-cell black border inside the
//   10-cell tag). With reversed_border (tagStandard*, tagCircle*, tagCustom48h12)
//   the quad's ring is white with a black ring outside it, and data cells lie
//   both inside and outside the rings.
// - Bit i of code c (most significant first) is cell
//   (border_start + bit_x[i], border_start + bit_y[i]), column then row of the
//   printed tag read upright (row 0 at the top), border_start =
//   (total_width - width_at_border) / 2; a set bit is a white cell.
// - Movable, not copyable; owns the libapriltag object. Thread-safe to read.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plantshadow/core/error.h"

// libapriltag's family type; only vision/*.cc look inside it.
struct apriltag_family;

namespace plantshadow {

struct TagFamilyLayout {
  std::string name;
  int total_width = 0;      // cells across the whole tag
  int width_at_border = 0;  // cells across the detected quad
  bool reversed_border = false;
  int num_bits = 0;
  int num_codes = 0;
  int min_hamming = 0;  // the family's minimum Hamming distance (the "h" in 52h13)
};

// A data cell of the layout: column and row in [0, total_width), row 0 at the top.
struct TagCell {
  int column = 0;
  int row = 0;
};

class TagFamily {
 public:
  static Result<TagFamily> Create(const std::string& name);

  TagFamily(TagFamily&&) noexcept;
  TagFamily& operator=(TagFamily&&) noexcept;
  TagFamily(const TagFamily&) = delete;
  TagFamily& operator=(const TagFamily&) = delete;
  ~TagFamily();

  const TagFamilyLayout& layout() const { return layout_; }
  // Data cells in bit order (bit 0 is the code's most significant bit).
  const std::vector<TagCell>& data_cells() const { return data_cells_; }
  // Code word of `id`; precondition 0 <= id < num_codes.
  std::uint64_t code(int id) const;

  // The libapriltag object, for the detector wrapper (vision/*.cc) only.
  apriltag_family* native() const { return family_; }

 private:
  TagFamily() = default;
  void Release();

  apriltag_family* family_ = nullptr;
  void (*destroy_)(apriltag_family*) = nullptr;
  TagFamilyLayout layout_;
  std::vector<TagCell> data_cells_;
};

// Names of all families in the registry, in a fixed order.
const std::vector<std::string>& TagFamilyNames();

// The layout of a family by name (creates and frees the family: cheap).
Result<TagFamilyLayout> GetTagFamilyLayout(const std::string& family);

}  // namespace plantshadow
