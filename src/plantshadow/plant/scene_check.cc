#include "plantshadow/plant/scene_check.h"

#include <algorithm>
#include <sstream>
#include <vector>

namespace plantshadow {
namespace {

constexpr double kTolerance = 0.001;  // metres

std::string Point(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os.precision(4);
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return os.str();
}

// `below`: how far under z = 0 the point may lie (a floor below its nominal level).
bool InsideHall(const Hall& hall, const Eigen::Vector3d& p, double below = 0.0) {
  return p.x() >= -kTolerance && p.x() <= hall.length + kTolerance && p.y() >= -kTolerance &&
         p.y() <= hall.width + kTolerance && p.z() >= -kTolerance - below && p.z() <= hall.height + kTolerance;
}

bool InsideColumn(const Column& c, const Hall& hall, const Eigen::Vector3d& p, double margin) {
  return std::abs(p.x() - c.centre.x()) < c.size.x() / 2 - margin &&
         std::abs(p.y() - c.centre.y()) < c.size.y() / 2 - margin && p.z() > margin && p.z() < hall.height - margin;
}

class Checker {
 public:
  explicit Checker(const Plant& plant) : plant_(plant) {}

  Status Fail(const std::string& element, const std::string& what) const {
    return MakeError(ErrorCode::kInvalidArgument,
                     (plant_.source_path.empty() ? std::string("plant") : plant_.source_path) + ": " + element + ": " + what);
  }
  static std::string Name(const char* list, size_t i, const std::string& id) {
    return std::string(list) + "[" + std::to_string(i) + "] (" + id + ")";
  }

  // The first facility box or column holding `p` (skipping facility `skip`), as words.
  std::optional<std::string> Obstacle(const Eigen::Vector3d& p, const Facility* skip) const {
    for (const auto& c : plant_.hall.columns)
      if (InsideColumn(c, plant_.hall, p, kTolerance)) return "column " + c.id;
    for (const auto& f : plant_.facilities) {
      if (&f == skip || f.shape.kind != Shape::Kind::kBox) continue;
      auto pose = SceneFacilityPose(plant_, f);
      if (!pose) continue;
      if (InsideBox(f.shape, Inverse(*pose) * p, kTolerance)) return "the box of facility " + f.id;
    }
    return std::nullopt;
  }

 private:
  const Plant& plant_;
};

// The field a camera's position comes from: "simulation.camera", "simulation.cameras.CAM2",
// "camera.approximate_position", "cameras[1] (CAM2).approximate_position".
std::string CameraField(const Plant& plant, const std::string& id, bool truth) {
  if (plant.cameras.empty()) return truth ? "simulation.camera" : "camera.approximate_position";
  if (truth) return "simulation.cameras." + id;
  for (size_t i = 0; i < plant.cameras.size(); ++i)
    if (plant.cameras[i].id == id) return "cameras[" + std::to_string(i) + "] (" + id + ").approximate_position";
  return "cameras (" + id + ")";
}

std::string CameraWords(const std::vector<SceneCamera>& cameras) {
  if (cameras.size() == 1) return "the camera at " + Point(cameras[0].position);
  return "every one of the " + std::to_string(cameras.size()) + " cameras";
}

}  // namespace

std::optional<PlanarPose> SceneFacilityPose(const Plant& plant, const Facility& facility) {
  if (plant.simulation) {
    auto it = plant.simulation->plant_from_facility.find(facility.id);
    if (it != plant.simulation->plant_from_facility.end()) return it->second;
  }
  return facility.expected_plant_from_facility;
}

std::optional<Eigen::Vector3d> SceneCameraPosition(const Plant& plant) {
  if (plant.simulation) return plant.simulation->plant_from_camera.translation;
  return plant.camera.approximate_position;
}

std::vector<SceneCamera> SceneCameras(const Plant& plant) {
  std::vector<SceneCamera> out;
  if (plant.cameras.empty()) {
    if (auto p = SceneCameraPosition(plant)) out.push_back({"", CameraField(plant, "", plant.simulation.has_value()), *p});
    return out;
  }
  for (const CameraSpec& c : plant.cameras) {
    if (plant.simulation) {
      auto it = plant.simulation->plant_from_camera_by_id.find(c.id);
      if (it != plant.simulation->plant_from_camera_by_id.end()) {
        out.push_back({c.id, CameraField(plant, c.id, true), it->second.translation});
        continue;
      }
    }
    if (c.approximate_position) out.push_back({c.id, CameraField(plant, c.id, false), *c.approximate_position});
  }
  return out;
}

bool InsideBox(const Shape& box, const Eigen::Vector3d& x_in_facility, double margin) {
  if (box.kind != Shape::Kind::kBox) return false;
  const Eigen::Vector3d q = x_in_facility - box.origin;
  return std::abs(q.x()) < box.size.x() / 2 - margin && std::abs(q.y()) < box.size.y() / 2 - margin &&
         q.z() > margin && q.z() < box.size.z() - margin;
}

Status ValidateScene(const Plant& plant) {
  const Checker check(plant);
  const Hall& hall = plant.hall;
  const std::string hall_words = "outside the hall [0, " + std::to_string(hall.length) + "] x [0, " +
                                 std::to_string(hall.width) + "] x [0, " + std::to_string(hall.height) + "] m";

  for (size_t i = 0; i < hall.columns.size(); ++i) {
    const Column& c = hall.columns[i];
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5}) {
        const Eigen::Vector3d corner(c.centre.x() + sx * c.size.x(), c.centre.y() + sy * c.size.y(), 0.0);
        if (!InsideHall(hall, corner)) return check.Fail(Checker::Name("hall.columns", i, c.id), "reaches " + hall_words);
      }
  }

  const std::vector<SceneCamera> cameras = SceneCameras(plant);
  for (const SceneCamera& c : cameras) {
    if (!InsideHall(hall, c.position)) return check.Fail(c.field, "the camera at " + Point(c.position) + " is " + hall_words);
    if (auto obstacle = check.Obstacle(c.position, nullptr))
      return check.Fail(c.field, "the camera at " + Point(c.position) + " is inside " + *obstacle);
  }
  for (const CameraSpec& spec : plant.cameras.empty() ? std::vector<CameraSpec>{plant.camera} : plant.cameras) {
    if (spec.approximate_position && !InsideHall(hall, *spec.approximate_position))
      return check.Fail(CameraField(plant, spec.id, false), Point(*spec.approximate_position) + " is " + hall_words);
  }

  for (size_t i = 0; i < plant.landmarks.size(); ++i) {
    const Landmark& l = plant.landmarks[i];
    const std::string name = Checker::Name("landmarks", i, l.id);
    std::vector<std::pair<std::string, Eigen::Vector3d>> positions = {{"surveyed position", l.position}};
    if (plant.simulation) {
      auto it = plant.simulation->landmark_true_position.find(l.id);
      if (it != plant.simulation->landmark_true_position.end()) positions.emplace_back("true (bumped) position", it->second);
    }
    for (const auto& [what, p] : positions) {
      if (!InsideHall(hall, p)) return check.Fail(name, "the " + what + " " + Point(p) + " is " + hall_words);
      if (auto obstacle = check.Obstacle(p, nullptr))
        return check.Fail(name, "the " + what + " " + Point(p) + " is inside " + *obstacle + " (a tag is fixed on a surface)");
    }
    const Eigen::Vector3d p = positions.back().second;
    const Eigen::Vector3d normal = l.plant_from_tag_rotation.col(2);
    const bool faces_one = cameras.empty() || std::any_of(cameras.begin(), cameras.end(), [&](const SceneCamera& c) {
                             return normal.dot(c.position - p) > 0.0;
                           });
    if (!faces_one)
      return check.Fail(name, "the tag faces away from " + CameraWords(cameras) + " (its face normal is (" +
                                  std::to_string(normal.x()) + ", " + std::to_string(normal.y()) + ", " +
                                  std::to_string(normal.z()) + "))");
  }

  for (size_t i = 0; i < plant.facilities.size(); ++i) {
    const Facility& f = plant.facilities[i];
    const std::string name = Checker::Name("facilities", i, f.id);
    const Eigen::Vector3d marker_in_facility = f.facility_from_marker.position;
    if (InsideBox(f.shape, marker_in_facility, kTolerance))
      return check.Fail(name, "the measure mark at " + Point(marker_in_facility) +
                                  " (facility frame) is inside the facility's own box; put it on the surface (e.g. z = box top " +
                                  std::to_string(f.shape.origin.z() + f.shape.size.z()) + " m)");
    const auto pose = SceneFacilityPose(plant, f);
    if (!pose) continue;
    // The floor may lie below z = 0 within its tolerance (plant/floor.h).
    const double below = plant.floor.DepthAllowance();
    if (!InsideHall(hall, pose->position, below)) return check.Fail(name, "the facility origin " + Point(pose->position) + " is " + hall_words);
    const Eigen::Vector3d marker = *pose * marker_in_facility;
    if (!InsideHall(hall, marker, below)) return check.Fail(name, "the measure mark " + Point(marker) + " is " + hall_words);
    if (auto obstacle = check.Obstacle(marker, &f))
      return check.Fail(name, "the measure mark " + Point(marker) + " is inside " + *obstacle);
    const bool below_one = cameras.empty() || std::any_of(cameras.begin(), cameras.end(), [&](const SceneCamera& c) {
                             return marker.z() < c.position.z();
                           });
    if (!below_one)
      return check.Fail(name, "the face-up measure mark " + Point(marker) + " is not below " + CameraWords(cameras));
  }
  return Status::Ok();
}

}  // namespace plantshadow
