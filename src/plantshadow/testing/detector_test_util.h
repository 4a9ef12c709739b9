// Tests only: one detector with libapriltag's defaults (apriltag_detector.h),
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
