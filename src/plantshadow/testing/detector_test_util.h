// Tests only: one detector with the detector's defaults (apriltag_detector.h:
// tagStandard52h13, 1 error bit, the sRGB response of the virtual camera's frames),
// created on first use and shared by the tests of an executable, since creating
// one builds the family's code table.
#pragma once

#include <utility>

#include "plantshadow/vision/apriltag_detector.h"

namespace plantshadow::vision_test {

inline AprilTagDetector& SharedDetector() {
  static AprilTagDetector detector = std::move(AprilTagDetector::Create({}).value());
  return detector;
}

}  // namespace plantshadow::vision_test
