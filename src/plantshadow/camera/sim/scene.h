// The virtual camera's scene: the plant as the camera truly sees it.
//
// Contract. BuildScene(plant) turns a Plant with its SimulationSpec into
//   - the hall [0, L] x [0, W] x [0, H]: floor (1 m slabs of a few grey levels),
//     walls (2 m x 1 m panels), ceiling; rendered by ray casting;
//   - boxes (oriented, plant frame): every facility at its TRUE pose
//     HallTruth::PlantFromFacility (plant/hall_truth.h: the simulation's pose on
//     the simulated floor) (box: Shape::size and ::origin; a model
//     facility is rendered as a box of Shape::size, its bounding size, for now),
//     and every column from floor to ceiling;
//   - tags: measure marks at HallTruth::PlantFromMarker (the true facility *
//     facility_from_marker, tilted by simulation.marker_tilt; tag +z along the
//     plant's +z when level, +x at the mark's yaw), each printed at
//     HallTruth::TagScale times the nominal size (landmarks too); landmarks at their true position
//     (simulation->landmark_true_position[id] when bumped, else the survey position)
//     with plant_from_tag_rotation. Tag frame T as in plant/plant.h: +x right, +y up
//     of the printed tag, +z out of the printed face.
// The printed tag: the family's bitmap (vision/tag_image.h, total_width cells, row 0
// at the top) spans the tag's outer edge; MarkerSpec::size/edge give its metres
// (outer edge = QuadEdge() * total_width / width_at_border). The sheet it is printed
// on adds a white margin of one cell all round (paper), so black data cells at the
// edge of reversed-border families never merge with a dark background.
// Errors: no simulation section, a facility without a true pose, an unknown tag
// family or an id outside it, a camera outside the hall: typed errors naming the
// element.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/rigid3.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

// An oriented box: points x_in_box with |x_i| <= half_size_i, at plant_from_box.
struct SceneBox {
  std::string owner;  // facility or column id, for messages
  Rigid3d plant_from_box;
  Eigen::Vector3d half_size = Eigen::Vector3d::Constant(0.5);
  float albedo = 128.0f;  // grey level of the box under full light
};

struct SceneTag {
  int tag_id = -1;
  bool is_landmark = false;
  std::string owner;  // landmark or facility id
  Rigid3d plant_from_tag;
  double quad_edge = 0.0;   // metres: the detected quad (width_at_border cells)
  double outer_edge = 0.0;  // metres: the whole bitmap (total_width cells)
  double cell = 0.0;        // metres per cell
  int total_width = 0;
  int width_at_border = 0;
  cv::Mat bitmap;  // CV_8UC1, total_width x total_width, 0 black / 255 white

  // The detected quad's corners in T, in libapriltag's corner order (see
  // renderer.h): bottom-left, bottom-right, top-right, top-left of the printed tag.
  std::array<Eigen::Vector3d, 4> QuadCornersInTag() const;
};

struct Scene {
  Hall hall;
  std::vector<SceneBox> boxes;
  std::vector<SceneTag> tags;
  Rigid3d plant_from_camera;  // the true camera pose
  std::vector<std::string> notes;  // simplifications made, for logs (e.g. model as box)
};

Result<Scene> BuildScene(const Plant& plant);

// Ray-box intersection: the smallest t >= t_min at which x = origin + t * direction
// enters `box` (or leaves it, when the origin is inside); +inf if it misses.
double IntersectBox(const SceneBox& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                    double t_min = 0.0);

}  // namespace plantshadow
