// The slab test (Kay & Kajiya 1986) of a line against an axis-aligned box, the
// one piece shared by the virtual camera's ray casting (camera/sim/scene.h) and
// the line-of-sight check (plant/line_of_sight.h), which read the interval
// differently (first hit of a ray; entry of a segment).
//
// LineBoxInterval(o, d, lo, hi, &t_enter, &t_exit): true iff the line
// x(t) = o + t d meets the box [lo, hi]; then x(t) is inside it exactly for
// t in [t_enter, t_exit] (t_enter may be -inf and t_exit +inf only if d is 0).
// A component of d below 1e-15 in magnitude counts as parallel to its slabs.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace plantshadow {

inline bool LineBoxInterval(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                            const Eigen::Vector3d& hi, double* t_enter, double* t_exit) {
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    double a = (lo[i] - o[i]) / d[i];
    double b = (hi[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1) return false;
  *t_enter = t0;
  *t_exit = t1;
  return true;
}

}  // namespace plantshadow
