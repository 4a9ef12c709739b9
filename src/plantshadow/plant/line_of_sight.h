// Line of sight at the planned layout: does anything the plant file knows of
// stand between the camera and a tag? A hall column (floor to ceiling) or a
// facility's box at its expected pose; facilities without an expected pose and
// model shapes are not known to block.
//
// BlockerOfSight(plant, eye, target, carrier): the blocker nearest the eye on the
// segment eye -> target, described for people ("column C4", "facility F108
// (Shelf 108)"), or nullopt when the line is clear. `carrier`, the facility the
// tag is fixed to, never counts (the tag lies on its surface), and the last
// `end_margin` metres before the target are not tested for the same reason.
// The scan uses it to tell a tag the camera cannot see from one that moved
// (scan/guided_search.h); `plant check` to warn about a hidden tag.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "plantshadow/plant/plant.h"

namespace plantshadow {

std::optional<std::string> BlockerOfSight(const Plant& plant, const Eigen::Vector3d& eye,
                                          const Eigen::Vector3d& target, const Facility* carrier = nullptr,
                                          double end_margin = 0.02);

// The tags hidden from the camera's approximate position at the planned layout
// (landmarks at their surveyed positions, marks at their facility's expected
// pose), each with a line for people, e.g. "landmark LE1 (tag 2) is hidden from
// the camera by column C9". Empty without an approximate camera position.
struct HiddenTag {
  int tag_id = -1;
  std::string message;
};
std::vector<HiddenTag> HiddenTags(const Plant& plant);

}  // namespace plantshadow
