// Tag geometry: the ideal corners of a tag's detected quad in the tag frame T.
//
//   corner_in_tag[i] = (e/2) * (a_i, -b_i, 0),  e = MarkerSpec::QuadEdge()
// with (a_i, b_i) libapriltag's ideal corners (-1,+1), (+1,+1), (+1,-1), (-1,-1)
// (vision/apriltag_detector.h): bottom-left, bottom-right, top-right, top-left
// of the printed tag, in the order of TagDetection::corners. Tag frame T of
// plant/plant.h: origin at the tag centre, +x right, +y up, +z out of the face.
// Precondition: quad_edge > 0 (PS_CHECK).
#pragma once

#include <array>

#include <Eigen/Core>

#include "plantshadow/plant/plant.h"

namespace plantshadow {

std::array<Eigen::Vector3d, 4> QuadCornersInTag(double quad_edge);
inline std::array<Eigen::Vector3d, 4> QuadCornersInTag(const MarkerSpec& spec) {
  return QuadCornersInTag(spec.QuadEdge());
}

// The point of the tag frame's plane z = 0 for ideal homography coordinates (a, b).
Eigen::Vector3d TagPointFromIdeal(double quad_edge, const Eigen::Vector2d& ideal);

}  // namespace plantshadow
