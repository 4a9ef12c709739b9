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

// Entries of libapriltag 3.3's decode table for `error_bits` corrected bits
// (its quick_decode_init): 3 (n + n b + n b (b-1) + n b (b-1) (b-2)), the last
// terms only up to error_bits, for n codes of b bits; 16 bytes each. Computed
// exactly in 64 bits.
std::uint64_t DecodeTableEntries(const TagFamilyLayout& layout, int error_bits);

// libapriltag computes that count in a 32-bit int: above this it wraps, builds
// a table too small for its codes and its insert loop never ends (tagCircle49h12
// with 3 bits: 22.3e9 entries). Such a request is refused before the table is built.
inline constexpr std::uint64_t kMaxDecodeTableEntries = 0x7FFFFFFF;
// And above this many bytes the table is refused as a memory hazard
// (tagStandard52h13 with 2 bits: 6.3 GB, 26 s, still allowed).
inline constexpr std::uint64_t kMaxDecodeTableBytes = 8ULL << 30;
inline constexpr std::uint64_t kDecodeTableEntryBytes = 16;

// Ok, or a kInvalidArgument error naming the family, the bits and the size.
Status CheckDecodeTableSize(const TagFamilyLayout& layout, int error_bits);

// The decode table a family gets by default: well inside the 400 MB peak-memory
// floor of a capture (render + detect + scans: about 110 MB besides the table).
inline constexpr std::uint64_t kDecodeTableBudgetBytes = 200ULL << 20;

// The error bits a family is detected with by default: the most, up to
// libapriltag's own default of 2, that the family's Hamming distance allows
// (2 b < min_hamming) and whose decode table fits kDecodeTableBudgetBytes.
// libapriltag 3.3: tag16h5, tag25h9, tag36h10, tag36h11, tagCircle21h7,
// tagStandard41h12 get 2 (tagStandard41h12: 171 MB); tagStandard52h13 (2 bits:
// 6.3 GB), tagCircle49h12 (7.6 GB) and tagCustom48h12 (4.7 GB) get 1.
int DefaultErrorBits(const TagFamilyLayout& layout);

}  // namespace plantshadow
