#include "plantshadow/plant/hall_truth.h"

#include <cmath>
#include <random>

#include "plantshadow/core/error.h"
#include "plantshadow/core/units.h"

namespace plantshadow {

HallTruth::HallTruth(const Plant& plant) : plant_(plant) {
  PS_CHECK(plant.simulation.has_value(), "HallTruth: the plant has no simulation section");
  floor_ = FloorField::Make(plant.simulation->floor, plant.hall.length, plant.hall.width);
}

std::optional<PlanarPose> HallTruth::PlantFromFacility(const std::string& id) const {
  const auto it = plant_.simulation->plant_from_facility.find(id);
  if (it == plant_.simulation->plant_from_facility.end()) return std::nullopt;
  PlanarPose pose = it->second;
  pose.position.z() += floor_.HeightAt(pose.position.x(), pose.position.y());
  return pose;
}

Rigid3d HallTruth::PlantFromMarker(const Facility& facility) const {
  const std::optional<PlanarPose> plant_from_facility = PlantFromFacility(facility.id);
  PS_CHECK(plant_from_facility.has_value(), "HallTruth::PlantFromMarker: no true pose of " + facility.id);
  const Rigid3d level = (*plant_from_facility * facility.facility_from_marker).ToRigid();
  const auto tilt = plant_.simulation->marker_tilt.find(facility.id);
  if (tilt == plant_.simulation->marker_tilt.end()) return level;
  // Roll about the mark's x, pitch about its y, in its own frame: its centre stays.
  const Eigen::Matrix3d r = level.RotationMatrix() * RotX(tilt->second.x()) * RotY(tilt->second.y());
  return Rigid3d(r, level.translation);
}

double HallTruth::TagScale(int tag_id) const {
  const PrintScaleTruth& print = plant_.simulation->print_scale;
  if (print.per_tag_sigma == 0.0) return 1.0 + print.batch;
  std::mt19937 rng(plant_.simulation->seed * 40503u + static_cast<unsigned>(tag_id) * 2246822519u + 5u);
  std::normal_distribution<double> n(0.0, 1.0);
  return 1.0 + print.batch + print.per_tag_sigma * n(rng);
}

}  // namespace plantshadow
