#include "plantshadow/plant/plant.h"

namespace plantshadow {

double MarkerSpec::QuadEdge() const {
  if (edge == TagSizeEdge::kBorder) return size;
  // width_at_border / total_width of libapriltag's families (apriltag 3.3 tag*.c).
  struct Ratio {
    const char* family;
    double border_cells;
    double total_cells;
  };
  static constexpr Ratio kRatios[] = {
      {"tagStandard52h13", 6, 10}, {"tagStandard41h12", 5, 9}, {"tagCustom48h12", 6, 10},
      {"tagCircle49h12", 5, 11},   {"tagCircle21h7", 5, 9},    {"tag36h11", 8, 10},
      {"tag25h9", 7, 9},           {"tag16h5", 6, 8},
  };
  for (const auto& r : kRatios)
    if (family == r.family) return size * r.border_cells / r.total_cells;
  return size;  // unknown family: validation rejects it before this is used
}

const Facility* Plant::FindFacility(const std::string& id) const {
  for (const auto& f : facilities)
    if (f.id == id) return &f;
  return nullptr;
}

const Landmark* Plant::FindLandmarkByTag(int tag_id) const {
  for (const auto& l : landmarks)
    if (l.tag_id == tag_id) return &l;
  return nullptr;
}

const Facility* Plant::FindFacilityByTag(int tag_id) const {
  for (const auto& f : facilities)
    if (f.tag_id == tag_id) return &f;
  return nullptr;
}

}  // namespace plantshadow
