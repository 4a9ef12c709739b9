// Visiting order of camera directions: a short tour in slew time.
//
//   cost(a, b) = max(T(|pan_b - pan_a|), T(|tilt_b - tilt_a|), k |zoom_b - zoom_a|)
//   T(D) = trapezoidal move time at speed v and acceleration a (the axes and the
//   zoom move together, so the slowest decides; k = zoom travel seconds per step)
//
// The tour starts at `start`, is built by nearest neighbour and improved by 2-opt
// (open path, no return) until no exchange shortens it or `max_passes` is spent.
// Pan differences take the shorter way round (the pan axis is endless).
#pragma once

#include <vector>

#include "plantshadow/geometry/bearing.h"

namespace plantshadow {

struct CameraTarget {
  PanTilt aim;
  double zoom = 1.0;
};

struct SlewModel {
  double zoom_seconds_per_step = 2.5 / 9998.0;  // full zoom travel 2.5 s (virtual M5525-E default)
  double speed_rad_s = 150.0 * 3.14159265358979323846 / 180.0;         // 150 deg/s
  double acceleration_rad_s2 = 300.0 * 3.14159265358979323846 / 180.0;  // 300 deg/s^2
  double SlewTime(const PanTilt& a, const PanTilt& b) const;
  double SlewTime(const CameraTarget& a, const CameraTarget& b) const;
};

// Indices into `targets` in visiting order (every index once).
std::vector<int> PlanVisitOrder(const CameraTarget& start, const std::vector<CameraTarget>& targets,
                                const SlewModel& slew, int max_passes = 20);

// Slew time of the whole tour from `start`.
double TourTime(const CameraTarget& start, const std::vector<CameraTarget>& targets, const std::vector<int>& order,
                const SlewModel& slew);

}  // namespace plantshadow
