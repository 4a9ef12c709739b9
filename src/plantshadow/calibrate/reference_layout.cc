#include "plantshadow/calibrate/reference_layout.h"

#include <optional>

#include "plantshadow/plant/hall_truth.h"
#include "plantshadow/vision/tag_geometry.h"

namespace plantshadow {

const ReferenceTag* ReferenceLayout::Find(int tag_id) const {
  for (const ReferenceTag& t : tags)
    if (t.tag_id == tag_id) return &t;
  return nullptr;
}

Eigen::Vector3d ReferenceLayout::DirectionInCamera(const Eigen::Vector3d& x_in_plant) const {
  return (Inverse(plant_from_camera) * x_in_plant).normalized();
}

PanTilt ReferenceLayout::TrueDirectionOf(const ReferenceTag& tag) const {
  return PanTiltFromBearing(DirectionInCamera(tag.centre_in_plant));
}

Result<ReferenceLayout> ReferenceLayoutFromPlant(const Plant& plant, const ReferenceLayoutOptions& options) {
  ReferenceLayout layout;
  if (options.plant_from_camera) {
    layout.plant_from_camera = *options.plant_from_camera;
    layout.pose_source = "given";
  } else if (plant.simulation) {
    layout.plant_from_camera = plant.simulation->plant_from_camera;
    layout.pose_source = "simulation truth";
  } else {
    return MakeError(ErrorCode::kInvalidArgument,
                     plant.source_path + ": a calibration needs the camera's pose (the plant has no simulation "
                                         "section): give it with --camera-pose X,Y,Z,ROLL_DEG,PITCH_DEG,YAW_DEG");
  }
  const std::array<Eigen::Vector3d, 4> in_tag = QuadCornersInTag(plant.markers);
  // The truth as the virtual camera renders it (plant/hall_truth.h: the floor
  // under each facility, a mark's tilt, each tag's printed scale).
  std::optional<HallTruth> hall;
  if (plant.simulation) hall.emplace(plant);
  auto add = [&](int tag_id, const std::string& owner, const Rigid3d& plant_from_tag) {
    ReferenceTag t;
    t.tag_id = tag_id;
    t.owner = owner;
    t.centre_in_plant = plant_from_tag.translation;
    const double scale = hall ? hall->TagScale(tag_id) : 1.0;
    for (size_t i = 0; i < 4; ++i) t.corners_in_plant[i] = plant_from_tag * (scale * in_tag[i]);
    layout.tags.push_back(t);
  };
  for (const Landmark& l : plant.landmarks) {
    Eigen::Vector3d position = l.position;
    if (plant.simulation) {
      auto it = plant.simulation->landmark_true_position.find(l.id);
      if (it != plant.simulation->landmark_true_position.end()) position = it->second;
    }
    add(l.tag_id, l.id, Rigid3d(l.plant_from_tag_rotation, position));
  }
  for (const Facility& f : plant.facilities) {
    if (hall) {
      if (hall->PlantFromFacility(f.id)) add(f.tag_id, f.id, hall->PlantFromMarker(f));
    } else if (options.marks_at_expected_pose && f.expected_plant_from_facility) {
      add(f.tag_id, f.id, f.expected_plant_from_facility->ToRigid() * f.facility_from_marker.ToRigid());
    }
  }
  if (layout.tags.empty())
    return MakeError(ErrorCode::kInvalidArgument, plant.source_path + ": no reference tag (no landmark, no placed mark)");
  return layout;
}

}  // namespace plantshadow
