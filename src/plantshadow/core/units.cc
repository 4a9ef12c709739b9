#include "plantshadow/core/units.h"

#include <cmath>

namespace plantshadow {

double WrapAngle(double rad) {
  double wrapped = std::remainder(rad, 2.0 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

}  // namespace plantshadow
