#include "plantshadow/camera/sim/sim_intrinsics.h"

#include <cmath>

#include "plantshadow/core/error.h"
#include "plantshadow/core/units.h"

namespace plantshadow {

namespace {
double FocalFromHfov(int width, double hfov_rad) { return 0.5 * width / std::tan(0.5 * hfov_rad); }
}  // namespace

Intrinsics SimIntrinsicsAtZoom(const ImagingModel& imaging, double zoom) {
  PS_CHECK(zoom >= kSimMinZoom && zoom <= kSimMaxZoom, "zoom step out of 1..9999");
  PS_CHECK(imaging.hfov_tele_deg > 0.0 && imaging.hfov_tele_deg <= imaging.hfov_wide_deg &&
               imaging.hfov_wide_deg < 180.0,
           "field of view must satisfy 0 < tele <= wide < 180 deg");
  PS_CHECK(imaging.width > 0 && imaging.height > 0, "image size must be positive");
  const double f_wide = FocalFromHfov(imaging.width, DegToRad(imaging.hfov_wide_deg));
  const double f_tele = FocalFromHfov(imaging.width, DegToRad(imaging.hfov_tele_deg));
  const double s = (zoom - kSimMinZoom) / (kSimMaxZoom - kSimMinZoom);
  const double f = f_wide * std::pow(f_tele / f_wide, s);
  Intrinsics k;
  k.fx = f;
  k.fy = f;
  k.cx = 0.5 * (imaging.width - 1);
  k.cy = 0.5 * (imaging.height - 1);
  k.width = imaging.width;
  k.height = imaging.height;
  return k;
}

double SimHorizontalFovAtZoom(const ImagingModel& imaging, double zoom) {
  const Intrinsics k = SimIntrinsicsAtZoom(imaging, zoom);
  return 2.0 * std::atan(0.5 * imaging.width / k.fx);
}

}  // namespace plantshadow
