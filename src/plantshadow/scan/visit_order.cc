#include "plantshadow/scan/visit_order.h"

#include <cmath>
#include <limits>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

double AxisTime(double distance, double v, double a) {
  if (distance <= 0.0) return 0.0;
  if (distance >= v * v / a) return distance / v + v / a;
  return 2.0 * std::sqrt(distance / a);
}

}  // namespace

double SlewModel::SlewTime(const PanTilt& a, const PanTilt& b) const {
  const double dpan = std::abs(WrapAngle(b.pan - a.pan));
  const double dtilt = std::abs(b.tilt - a.tilt);
  return std::max(AxisTime(dpan, speed_rad_s, acceleration_rad_s2), AxisTime(dtilt, speed_rad_s, acceleration_rad_s2));
}

double SlewModel::SlewTime(const CameraTarget& a, const CameraTarget& b) const {
  return std::max(SlewTime(a.aim, b.aim), zoom_seconds_per_step * std::abs(b.zoom - a.zoom));
}

std::vector<int> PlanVisitOrder(const CameraTarget& start, const std::vector<CameraTarget>& directions,
                                const SlewModel& slew, int max_passes) {
  const int n = static_cast<int>(directions.size());
  std::vector<int> order;
  order.reserve(directions.size());
  std::vector<bool> used(directions.size(), false);
  CameraTarget here = start;
  for (int step = 0; step < n; ++step) {
    int best = -1;
    double best_time = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      if (used[i]) continue;
      const double t = slew.SlewTime(here, directions[i]);
      if (t < best_time) {
        best_time = t;
        best = i;
      }
    }
    used[best] = true;
    order.push_back(best);
    here = directions[best];
  }
  // 2-opt on the open path start -> order[0] -> ... -> order[n-1]: reversing the
  // segment [i, j] replaces edges (i-1, i) and (j, j+1) by (i-1, j) and (i, j+1).
  auto at = [&](int k) -> const CameraTarget& { return k < 0 ? start : directions[order[k]]; };
  for (int pass = 0; pass < max_passes; ++pass) {
    bool improved = false;
    for (int i = 0; i < n - 1; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const double before = slew.SlewTime(at(i - 1), at(i)) + (j + 1 < n ? slew.SlewTime(at(j), at(j + 1)) : 0.0);
        const double after = slew.SlewTime(at(i - 1), at(j)) + (j + 1 < n ? slew.SlewTime(at(i), at(j + 1)) : 0.0);
        if (after + 1e-12 < before) {
          std::reverse(order.begin() + i, order.begin() + j + 1);
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
  return order;
}

double TourTime(const CameraTarget& start, const std::vector<CameraTarget>& directions, const std::vector<int>& order,
                const SlewModel& slew) {
  double total = 0.0;
  CameraTarget here = start;
  for (int i : order) {
    total += slew.SlewTime(here, directions[i]);
    here = directions[i];
  }
  return total;
}

}  // namespace plantshadow
