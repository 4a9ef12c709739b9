// Scene sanity: geometry that parses but cannot be a real plant, or that the
// camera could never measure. Runs on a parsed Plant (plant_file.h).
//
// Contract: ValidateScene(plant) is Ok iff all of these hold (tolerance 1 mm;
// the FIRST violation is reported, naming the element, e.g.
// "plant.yaml: landmarks[2] (L3): ..."):
//   - columns, landmarks, the camera (true pose, else the approximate
//     position) and every facility origin and measure mark (true pose in a
//     simulated plant, else the expected pose where given) lie inside the hall
//     [0, length] x [0, width] x [0, height];
//   - a measure mark is not inside its own facility's box (a mark is fixed on
//     the surface), nor inside another facility's box or a column;
//   - a landmark (its true position if bumped, else the surveyed one) is not
//     inside a column or a facility's box;
//   - every tag faces a camera: a landmark's +z has a positive component
//     toward the camera (wall tags face into the hall), a measure mark (face-up)
//     lies below the camera; with a `cameras:` list every camera is checked
//     for position, and a tag must face at least one of them.
// Preconditions: none (any parsed Plant); a plant without simulation and
// without camera.approximate_position skips the camera-related checks.
#pragma once

#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

Status ValidateScene(const Plant& plant);

// The pose used for scene checks: the true pose in a simulated plant, else the
// expected one; nullopt if neither is known.
std::optional<PlanarPose> SceneFacilityPose(const Plant& plant, const Facility& facility);

// The camera position used for scene checks (true, else approximate).
std::optional<Eigen::Vector3d> SceneCameraPosition(const Plant& plant);

// Every camera's position used for scene checks (true, else approximate; cameras
// with neither are left out), with the field it comes from for messages.
struct SceneCamera {
  std::string id;     // "" for the one camera of a `camera:` section
  std::string field;  // e.g. "simulation.cameras.CAM2"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};
std::vector<SceneCamera> SceneCameras(const Plant& plant);

// True if `x_in_facility` is inside the box deeper than `margin` metres on every face.
bool InsideBox(const Shape& box, const Eigen::Vector3d& x_in_facility, double margin);

}  // namespace plantshadow
