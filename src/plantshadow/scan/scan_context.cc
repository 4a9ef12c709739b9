#include "plantshadow/scan/scan_context.h"

namespace plantshadow {

std::set<int> ScanContext::ExpectedTags() const {
  std::set<int> tags;
  for (const auto& l : plant.landmarks) tags.insert(l.tag_id);
  for (const auto& f : plant.facilities) tags.insert(f.tag_id);
  return tags;
}

bool ScanContext::IsExpected(int tag_id) const {
  return plant.FindLandmarkByTag(tag_id) != nullptr || plant.FindFacilityByTag(tag_id) != nullptr;
}

}  // namespace plantshadow
