#include "plantshadow/camera/sim/sim_intrinsics.h"

#include <cmath>

#include "plantshadow/camera/zoom_model.h"
#include "plantshadow/core/error.h"
#include "plantshadow/core/units.h"

namespace plantshadow {

Intrinsics SimIntrinsicsAtZoom(const ImagingModel& imaging, double zoom) {
  PS_CHECK(zoom >= kSimMinZoom && zoom <= kSimMaxZoom, "zoom step out of 1..9999");
  PS_CHECK(imaging.hfov_tele_deg > 0.0 && imaging.hfov_tele_deg <= imaging.hfov_wide_deg &&
               imaging.hfov_wide_deg < 180.0,
           "field of view must satisfy 0 < tele <= wide < 180 deg");
  PS_CHECK(imaging.width > 0 && imaging.height > 0, "image size must be positive");
  // The product's zoom model (camera/zoom_model.h), in its field-of-view form.
  const Result<ZoomModel> model = ZoomModel::FromFieldOfView(imaging.width, imaging.height,
                                                             DegToRad(imaging.hfov_wide_deg),
                                                             DegToRad(imaging.hfov_tele_deg), kSimMinZoom, kSimMaxZoom);
  PS_CHECK(model.ok(), "zoom model from a checked imaging model");
  return model->IntrinsicsAt(zoom);
}

double SimHorizontalFovAtZoom(const ImagingModel& imaging, double zoom) {
  const Intrinsics k = SimIntrinsicsAtZoom(imaging, zoom);
  return 2.0 * std::atan(0.5 * imaging.width / k.fx);
}

}  // namespace plantshadow
