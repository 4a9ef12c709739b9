#include "plantshadow/vision/tag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace plantshadow {
namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

constexpr FamilyEntry kFamilies[] = {
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

}  // namespace

const std::vector<std::string>& TagFamilyNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& f : kFamilies) v.emplace_back(f.name);
    return v;
  }();
  return names;
}

Result<TagFamily> TagFamily::Create(const std::string& name) {
  for (const auto& entry : kFamilies) {
    if (name != entry.name) continue;
    TagFamily family;
    family.family_ = entry.create();
    if (family.family_ == nullptr) {
      return MakeError(ErrorCode::kInternal, "libapriltag could not create tag family '" + name + "'");
    }
    family.destroy_ = entry.destroy;
    const apriltag_family_t& f = *family.family_;
    family.layout_.name = name;
    family.layout_.total_width = f.total_width;
    family.layout_.width_at_border = f.width_at_border;
    family.layout_.reversed_border = f.reversed_border;
    family.layout_.num_bits = static_cast<int>(f.nbits);
    family.layout_.num_codes = static_cast<int>(f.ncodes);
    family.layout_.min_hamming = static_cast<int>(f.h);
    const int border_start = (f.total_width - f.width_at_border) / 2;
    family.data_cells_.reserve(f.nbits);
    for (uint32_t i = 0; i < f.nbits; ++i) {
      // bit_x/bit_y are stored as uint32_t but are signed offsets from the
      // quad's corner (cells outside the quad are negative).
      const int bx = static_cast<int>(static_cast<std::int32_t>(f.bit_x[i]));
      const int by = static_cast<int>(static_cast<std::int32_t>(f.bit_y[i]));
      TagCell cell{border_start + bx, border_start + by};
      PS_CHECK(cell.column >= 0 && cell.column < f.total_width && cell.row >= 0 && cell.row < f.total_width,
               "libapriltag family " + name + " has a data cell outside its layout");
      family.data_cells_.push_back(cell);
    }
    return family;
  }
  std::string known;
  for (const auto& n : TagFamilyNames()) known += (known.empty() ? "" : ", ") + n;
  return MakeError(ErrorCode::kNotFound, "unknown AprilTag family '" + name + "' (known: " + known + ")");
}

TagFamily::TagFamily(TagFamily&& other) noexcept
    : family_(std::exchange(other.family_, nullptr)),
      destroy_(std::exchange(other.destroy_, nullptr)),
      layout_(std::move(other.layout_)),
      data_cells_(std::move(other.data_cells_)) {}

TagFamily& TagFamily::operator=(TagFamily&& other) noexcept {
  if (this != &other) {
    Release();
    family_ = std::exchange(other.family_, nullptr);
    destroy_ = std::exchange(other.destroy_, nullptr);
    layout_ = std::move(other.layout_);
    data_cells_ = std::move(other.data_cells_);
  }
  return *this;
}

TagFamily::~TagFamily() { Release(); }

void TagFamily::Release() {
  if (family_ != nullptr && destroy_ != nullptr) destroy_(family_);
  family_ = nullptr;
}

std::uint64_t TagFamily::code(int id) const {
  PS_CHECK(family_ != nullptr, "TagFamily used after move");
  PS_CHECK(id >= 0 && id < layout_.num_codes, "tag id out of range");
  return family_->codes[id];
}

Result<TagFamilyLayout> GetTagFamilyLayout(const std::string& family) {
  auto f = TagFamily::Create(family);
  if (!f.ok()) return f.error();
  return f->layout();
}

std::uint64_t DecodeTableEntries(const TagFamilyLayout& layout, int error_bits) {
  const std::uint64_t n = static_cast<std::uint64_t>(std::max(layout.num_codes, 0));
  const std::uint64_t b = static_cast<std::uint64_t>(std::max(layout.num_bits, 0));
  std::uint64_t capacity = n;
  if (error_bits >= 1) capacity += n * b;
  if (error_bits >= 2 && b >= 1) capacity += n * b * (b - 1);
  if (error_bits >= 3 && b >= 2) capacity += n * b * (b - 1) * (b - 2);
  return 3 * capacity;
}

Status CheckDecodeTableSize(const TagFamilyLayout& layout, int error_bits) {
  const std::uint64_t entries = DecodeTableEntries(layout, error_bits);
  const double gb = static_cast<double>(entries * kDecodeTableEntryBytes) / 1e9;
  char size[64];
  std::snprintf(size, sizeof(size), "%.3g GB", gb);
  const std::string what = "family " + layout.name + " with " + std::to_string(error_bits) + " error bits";
  if (entries > kMaxDecodeTableEntries) {
    return MakeError(ErrorCode::kInvalidArgument,
                     what + " needs a decode table of " + std::to_string(entries) + " entries (" + size +
                         "), more than libapriltag can index (2^31 - 1); use fewer error bits");
  }
  if (entries * kDecodeTableEntryBytes > kMaxDecodeTableBytes) {
    return MakeError(ErrorCode::kInvalidArgument, what + " needs a decode table of " + size +
                                                      " (at most 8.6 GB allowed); use fewer error bits");
  }
  return Status::Ok();
}

int DefaultErrorBits(const TagFamilyLayout& layout) {
  for (int bits = 2; bits > 0; --bits) {
    if (2 * bits < layout.min_hamming &&
        DecodeTableEntries(layout, bits) * kDecodeTableEntryBytes <= kDecodeTableBudgetBytes) {
      return bits;
    }
  }
  return 0;
}

}  // namespace plantshadow
