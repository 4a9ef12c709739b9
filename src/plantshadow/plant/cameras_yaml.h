// The plant file's camera sections (plant/cameras.h), read and written for
// plant_file.cc: `camera:` or `cameras:`, and the simulation's true camera
// pose(s). Internal to plant/ (yaml-cpp is a private dependency).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "plantshadow/core/yaml_reader.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow::camera_yaml {

// Refuses URIs other than sim:, vapix://user@host[:port], onvif://user@host[:port][/path]
// and any that holds a password; `m` names the field "uri".
void CheckCameraUri(yaml_schema::MapReader& m, const std::string& uri);

// `camera:` (optional, one camera) or `cameras:` (a non-empty list; ids unique and
// valid, approximate_position required, network URIs unique); both is an error.
void ReadCameraSections(const yaml_schema::Parser& p, yaml_schema::MapReader& root, Plant& plant);

// simulation.camera (one-camera plant, required) or simulation.cameras (a list
// plant: a true pose for every camera id, no other ids; simulation.camera refused).
void ReadTrueCameraPoses(const yaml_schema::Parser& p, yaml_schema::MapReader& sim_map, const Plant& plant,
                         SimulationSpec& sim);

void EmitCameraSections(YAML::Emitter& out, const Plant& plant);
void EmitTrueCameraPoses(YAML::Emitter& out, const Plant& plant, const SimulationSpec& sim);

}  // namespace plantshadow::camera_yaml
