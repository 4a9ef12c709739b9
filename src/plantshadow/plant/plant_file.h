// The plant file (plant.yaml, docs/plant-file.md): text <-> Plant, with strict validation.
//
// Contract:
//   ParsePlantYaml(text) = Plant  such that  ParsePlantYaml(ToPlantYaml(p)) == p
//   (every number written with the shortest decimal that reads back to the same
//   double; angles pass through degrees, so they agree to ~1e-15 rad).
// Units in the file: lengths in metres (keys without a suffix: x, y, z, size,
// length ...), angles in degrees (every angle key ends in `_deg`). Inside the
// Plant everything is SI (metres, radians), see plant.h.
//
// Validation (each failure is an Error whose message is
//   "<source>:<line>: <field path>: <what was expected>, got <what was found>"
// with the 1-based line of the offending key or element; the FIRST failure is
// reported, parsing stops there):
//   - YAML syntax; unknown keys; duplicate keys; missing required fields;
//     wrong types (a number is a plain YAML scalar: "90 deg", "3m", ".nan",
//     "inf" and quoted "90" are refused); negative or zero sizes; NaN/inf;
//   - duplicate ids (landmarks, facilities, columns, stations: stations are
//     unique across the whole plant), a tag id used twice across landmarks and
//     facilities, a tag id outside its family's code range, an unknown marker
//     family (libapriltag 3.3 names);
//   - simulation: a facility without a true pose, a true pose or bumped landmark
//     naming an unknown id; mechanics/imaging fields out of range.
// Scene sanity is separate (ValidateScene): geometry that parses but cannot be
// a real plant. LoadPlantFile runs both; ParsePlantYaml only the first.
//
// Camera rotation in `simulation.camera`: plant_from_camera =
//   Rz(yaw_deg) * Ry(pitch_deg) * Rx(roll_deg)   (rotations about the plant's
// fixed axes, x first). A ceiling camera looking straight down (C's +z down,
// geometry/bearing.h) has roll_deg = 180, pitch_deg = 0; yaw_deg is then the
// plant direction of pan 0.
//
// Landmark orientation (plant_from_tag_rotation, tag frame per plant.h):
//   facing: up     R = Rz(yaw_deg)                     (tag lying face-up)
//   facing: down   R = Rz(yaw_deg) * Rx(180 deg)       (tag on a ceiling, face-down)
//   facing: wall   R = W(normal_yaw_deg) * Rx(-tilt_deg), where W has columns
//                  x = (-sin a, cos a, 0), y = (0, 0, 1), z = (cos a, sin a, 0):
//                  a vertical tag, +y up, its face looking along normal_yaw_deg;
//                  tilt_deg > 0 turns the face upward (toward a ceiling camera).
//   facing: custom R = Rz(yaw_deg) * Ry(pitch_deg) * Rx(roll_deg)
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/plant/plant.h"
#include "plantshadow/plant/scene_check.h"

namespace plantshadow {

// Parses plant YAML text. `source_name` (a file name) starts every message.
Result<Plant> ParsePlantYaml(const std::string& text, const std::string& source_name);

// Reads, parses and scene-validates a plant file; Plant::source_path = path.
// Also checks that every `model.file` exists (relative to the file's folder).
Result<Plant> LoadPlantFile(const std::filesystem::path& path);

// The plant as YAML that ParsePlantYaml reads back to the same values.
// Landmark orientations are written in the simplest `facing` form that
// reproduces the rotation to 1e-12, else as `facing: custom`.
std::string ToPlantYaml(const Plant& plant);

// ToPlantYaml written atomically (core/atomic_file.h).
Status SavePlantFile(const std::filesystem::path& path, const Plant& plant);


// The families a plant file may name (libapriltag 3.3) and their number of codes
// (valid ids 0..n-1). vision/tag_family.h holds the same families with the
// library itself; tag_image_test.cc checks the two agree.
const std::vector<std::string>& PlantFileTagFamilies();
std::optional<int> TagFamilyCodeCount(const std::string& family);

// Landmark orientation helpers (the `facing` forms above), radians.
Eigen::Matrix3d WallTagRotation(double normal_yaw, double tilt);
// plant_from_camera rotation from roll, pitch, yaw (the order above), radians.
Eigen::Matrix3d RotationFromRollPitchYaw(double roll, double pitch, double yaw);
// Inverse of RotationFromRollPitchYaw: (roll, pitch, yaw), pitch in [-pi/2, pi/2].
Eigen::Vector3d RollPitchYawFromRotation(const Eigen::Matrix3d& r);

}  // namespace plantshadow
