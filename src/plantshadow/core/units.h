// Units at the edges: SI (metres, radians, seconds) inside, degrees only where a
// name says so (`pan_deg`). These are the only conversions.
#pragma once

#include <numbers>

namespace plantshadow {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = kPi / 2.0;
constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }
constexpr double ArcsecToRad(double arcsec) { return DegToRad(arcsec / 3600.0); }

// Wraps an angle to (-pi, pi].
double WrapAngle(double rad);

}  // namespace plantshadow
