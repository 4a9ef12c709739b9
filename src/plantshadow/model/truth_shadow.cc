#include "plantshadow/model/truth_shadow.h"

#include "plantshadow/plant/hall_truth.h"

namespace plantshadow {

FacilityResult FacilityEntry(const Facility& facility) {
  FacilityResult r;
  r.id = facility.id;
  r.name = facility.name;
  r.kind = facility.kind;
  r.tag_id = facility.tag_id;
  r.found = false;
  return r;
}

Result<Shadow> ShadowFromTruth(const Plant& plant, const TruthShadowOptions& options) {
  if (!plant.simulation)
    return MakeError(ErrorCode::kInvalidArgument,
                     plant.source_path + ": a shadow of the truth needs the plant file's simulation section");
  Shadow s;
  s.plant_name = plant.name;
  s.hall_name = plant.hall_name;
  s.captured_at = options.captured_at;
  s.camera = "sim:";
  s.method = options.method;
  s.strategy = options.strategy;
  s.plant_from_camera = plant.simulation->plant_from_camera;
  const HallTruth hall(plant);
  for (const Facility& f : plant.facilities) {
    const std::optional<PlanarPose> truth = hall.PlantFromFacility(f.id);
    if (!truth)
      return MakeError(ErrorCode::kNotFound,
                       plant.source_path + ": simulation: no true pose of facility " + f.id);
    FacilityResult r = FacilityEntry(f);
    r.found = true;
    r.plant_from_facility = *truth;  // z on the simulated floor
    r.plant_from_marker = r.plant_from_facility * f.facility_from_marker;
    r.covariance = options.covariance;
    r.observations = 1;
    s.facilities.push_back(r);
  }
  for (const Landmark& l : plant.landmarks) {
    LandmarkResult r;
    r.id = l.id;
    r.tag_id = l.tag_id;
    r.found = true;
    s.landmarks.push_back(r);
  }
  return s;
}

}  // namespace plantshadow
