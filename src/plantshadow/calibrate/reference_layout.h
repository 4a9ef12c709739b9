// ReferenceLayout: tags whose positions are known, and the camera's pose, for a
// calibration (calibrate/axis_calibration.h, calibrate/zoom_calibration.h).
//
//   d_in_camera(x) = R_cp^T (x - t_pc),   plant_from_camera = (R_pc, t_pc)
// is the true direction of a plant point from the camera centre; a calibration
// compares it with what the camera measures.
//
// ReferenceLayoutFromPlant(plant, options):
// - Camera pose: options.plant_from_camera if given; else the plant's simulation
//   truth (simulation.camera) when the plant has a simulation section; else a
//   kInvalidArgument error asking for it (a real camera's pose must be surveyed,
//   e.g. with a total station: the calibration is only as good as this pose).
// - Landmarks: every landmark, at its simulation truth position when the plant has
//   a simulation section (bumped landmarks), else at its surveyed position, with its
//   plant_from_tag_rotation and the marker spec's quad edge.
// - Measure marks: with a simulation section, at the true facility poses
//   (simulation.facilities); otherwise only with options.marks_at_expected_pose, at
//   each facility's expected_pose (a layout placed precisely for the calibration).
// - Corners: vision/tag_geometry.h QuadCornersInTag, libapriltag's corner order.
// Errors: no camera pose, no reference tag.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/bearing.h"
#include "plantshadow/geometry/rigid3.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

struct ReferenceTag {
  int tag_id = -1;
  std::string owner;  // landmark or facility id
  Eigen::Vector3d centre_in_plant = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 4> corners_in_plant{};  // detector corner order
};

struct ReferenceLayout {
  Rigid3d plant_from_camera;
  std::vector<ReferenceTag> tags;
  std::string pose_source;  // "simulation truth" | "given"

  const ReferenceTag* Find(int tag_id) const;
  // Unit direction of `x_in_plant` in the camera frame C.
  Eigen::Vector3d DirectionInCamera(const Eigen::Vector3d& x_in_plant) const;
  // The true pan/tilt of the direction to a tag's centre.
  PanTilt TrueDirectionOf(const ReferenceTag& tag) const;
};

struct ReferenceLayoutOptions {
  std::optional<Rigid3d> plant_from_camera;
  bool marks_at_expected_pose = false;
};

Result<ReferenceLayout> ReferenceLayoutFromPlant(const Plant& plant, const ReferenceLayoutOptions& options = {});

}  // namespace plantshadow
