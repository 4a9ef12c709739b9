// Several cameras in one plant: the `cameras:` list of a plant file
// (docs/plant-file.md, "Several cameras") and the per-camera view of a plant.
//
// A plant file has either one `camera:` section (today's files; the camera has
// no id) or a `cameras:` list of {id, uri, profile, approximate_position}; a
// simulated plant with a list gives the true pose of every camera under
// `simulation.cameras`, by id. In memory: Plant::cameras holds the list (empty
// for a one-camera plant), Plant::camera and SimulationSpec::plant_from_camera
// hold the first camera, SimulationSpec::plant_from_camera_by_id every camera.
//
// PlantForCamera(plant, id) is the one-camera plant that a single camera's
// capture works on: `camera` = that camera, the list dropped, the simulation's
// camera truth = that camera's, and a simulation seed of its own (each camera
// its own noise: seed' = seed + 7919 * (index + 1) mod 2^32 for list entry
// `index`; a one-camera plant is returned unchanged). Every capture stage
// below capture/ thus sees a one-camera plant.
#pragma once

#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

// True for a plant file with a `cameras:` list.
bool HasCameraList(const Plant& plant);

// The ids of the plant's cameras in file order; {""} for a one-camera plant.
std::vector<std::string> CameraIds(const Plant& plant);

// The camera with this id (for a one-camera plant: "" names its camera); null if none.
const CameraSpec* FindCamera(const Plant& plant, const std::string& camera_id);

// The one-camera plant of camera `camera_id` (see above). Error kInvalidArgument
// naming the known ids if there is no such camera.
Result<Plant> PlantForCamera(const Plant& plant, const std::string& camera_id);

// A camera id is 1-64 characters of A-Z a-z 0-9 _ - . (it names folders and files).
bool IsValidCameraId(const std::string& id);

}  // namespace plantshadow
