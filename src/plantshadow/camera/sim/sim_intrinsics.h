// Pinhole intrinsics of the virtual camera at a zoom step.
//
//   f(z) = f_wide + (f_tele - f_wide) (z - 1) / 9998,  f = (W / 2) / tan(hfov / 2)
//   cx = (W - 1) / 2, cy = (H - 1) / 2 (pixel centres at integer coordinates), fy = fx,
//   no distortion (k1 = k2 = 0).
//
// Figures (ImagingModel defaults, plant/plant.h): Axis M5525-E, 1920x1080, 10x
// optical zoom, horizontal field of view 59.2 deg (wide) to 6.0 deg (tele), as
// in Axis' datasheet for the M5525-E and the paper's section 4 (Hermann et al.
// 2023). Computed by camera/zoom_model.h (ZoomModel::FromFieldOfView): the focal
// length linear in the zoom step, as Axis' steps are (the evidence is in zoom_model.h);
// 2222 steps, the paper's rough-scan zoom, is 3.19x: 20.2 deg x 11.5 deg.
// Preconditions: 1 <= zoom <= 9999, 0 < hfov_tele <= hfov_wide < 180 deg.
#pragma once

#include "plantshadow/geometry/bearing.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

constexpr double kSimMinZoom = 1.0;
constexpr double kSimMaxZoom = 9999.0;

Intrinsics SimIntrinsicsAtZoom(const ImagingModel& imaging, double zoom);

// Horizontal field of view, radians, at `zoom`: 2 atan((W / 2) / f(z)).
double SimHorizontalFovAtZoom(const ImagingModel& imaging, double zoom);

}  // namespace plantshadow
