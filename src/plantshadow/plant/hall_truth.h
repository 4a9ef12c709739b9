// HallTruth: the simulated hall as it really is, from a plant's SimulationSpec.
//
//   floor height   h(x, y) = FloorField(simulation.floor) (plant/floor.h)
//   facility       true plant_from_facility = the stated pose with
//                  z = stated z (the base above the floor: a plinth) + h(x, y)
//                  at the facility's origin
//   measure mark   plant_from_marker = true facility * facility_from_marker,
//                  then rolled and pitched about its own centre by
//                  simulation.marker_tilt (the mark is not perfectly level;
//                  its centre stays where the mounting puts it)
//   tag scale      1 + print_scale.batch + print_scale.per_tag_sigma * n(tag),
//                  n a standard normal drawn from (seed, tag id): the printed
//                  size over the nominal size
// Every consumer of the truth (the virtual camera's scene, the truth shadow,
// the benchmarks) reads it here, so they agree.
// Precondition (PS_CHECK): the plant has a simulation section.
#pragma once

#include <optional>
#include <string>

#include "plantshadow/geometry/planar_pose.h"
#include "plantshadow/geometry/rigid3.h"
#include "plantshadow/plant/floor.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

class HallTruth {
 public:
  explicit HallTruth(const Plant& plant);

  double FloorHeight(double x, double y) const { return floor_.HeightAt(x, y); }
  const FloorField& floor() const { return floor_; }
  // The facility's true planar pose (z with the floor); nullopt if the simulation has none.
  std::optional<PlanarPose> PlantFromFacility(const std::string& id) const;
  // The mark's true 3D pose (tilt included); PS_CHECK: the facility has a true pose.
  Rigid3d PlantFromMarker(const Facility& facility) const;
  // The printed size of a tag over its nominal size.
  double TagScale(int tag_id) const;

 private:
  const Plant& plant_;
  FloorField floor_;
};

}  // namespace plantshadow
