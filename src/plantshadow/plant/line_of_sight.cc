#include "plantshadow/plant/line_of_sight.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plantshadow/geometry/line_box.h"

namespace plantshadow {
namespace {

// Entry parameter of the segment p + t d, t in [0, t_max], into the box
// [lo, hi], or +inf if it misses.
double EnterBox(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                const Eigen::Vector3d& hi, double t_max) {
  double t0 = 0.0;
  double t1 = 0.0;
  if (!LineBoxInterval(p, d, lo, hi, &t0, &t1)) return std::numeric_limits<double>::infinity();
  t0 = std::max(t0, 0.0);
  t1 = std::min(t1, t_max);
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

}  // namespace

std::optional<std::string> BlockerOfSight(const Plant& plant, const Eigen::Vector3d& eye,
                                          const Eigen::Vector3d& target, const Facility* carrier,
                                          double end_margin) {
  const Eigen::Vector3d d = target - eye;
  const double length = d.norm();
  if (length <= end_margin) return std::nullopt;
  const double t_max = 1.0 - end_margin / length;
  double nearest = std::numeric_limits<double>::infinity();
  std::optional<std::string> blocker;
  for (const Column& c : plant.hall.columns) {
    const Eigen::Vector3d lo(c.centre.x() - c.size.x() / 2, c.centre.y() - c.size.y() / 2, 0.0);
    const Eigen::Vector3d hi(c.centre.x() + c.size.x() / 2, c.centre.y() + c.size.y() / 2, plant.hall.height);
    const double t = EnterBox(eye, d, lo, hi, t_max);
    if (t < nearest) {
      nearest = t;
      blocker = "column " + c.id;
    }
  }
  for (const Facility& f : plant.facilities) {
    if (&f == carrier || !f.expected_plant_from_facility || f.shape.kind != Shape::Kind::kBox) continue;
    // In the box's frame: the facility frame shifted to the box's bottom centre.
    const PlanarPose facility_from_plant = Inverse(*f.expected_plant_from_facility);
    const Eigen::Vector3d p = facility_from_plant * eye - f.shape.origin;
    const Eigen::Vector3d q = facility_from_plant * target - f.shape.origin;
    const Eigen::Vector3d half(f.shape.size.x() / 2, f.shape.size.y() / 2, 0.0);
    const double t = EnterBox(p, q - p, -half, half + Eigen::Vector3d(0, 0, f.shape.size.z()), t_max);
    if (t < nearest) {
      nearest = t;
      blocker = "facility " + f.id + " (" + f.name + ")";
    }
  }
  return blocker;
}

std::vector<HiddenTag> HiddenTags(const Plant& plant) {
  std::vector<HiddenTag> out;
  if (!plant.camera.approximate_position) return out;
  const Eigen::Vector3d eye = *plant.camera.approximate_position;
  for (const Landmark& l : plant.landmarks)
    if (auto blocker = BlockerOfSight(plant, eye, l.position))
      out.push_back({l.tag_id, "landmark " + l.id + " (tag " + std::to_string(l.tag_id) +
                                   ") is hidden from the camera by " + *blocker});
  for (const Facility& f : plant.facilities) {
    if (!f.expected_plant_from_facility) continue;
    const Eigen::Vector3d mark = *f.expected_plant_from_facility * f.facility_from_marker.position;
    if (auto blocker = BlockerOfSight(plant, eye, mark, &f))
      out.push_back({f.tag_id, "facility " + f.id + ": its mark (tag " + std::to_string(f.tag_id) +
                                   ") is hidden from the camera by " + *blocker});
  }
  return out;
}

}  // namespace plantshadow
