// ZoomModel: camera zoom steps -> pinhole intrinsics (geometry/bearing.h).
//
// Two forms:
//  - field of view (FromFieldOfView): the lens' horizontal field of view at the
//    wide and tele ends, focal length log-linear in the zoom step between them,
//      f(z) = f_wide (f_tele / f_wide)^((z - z_min) / (z_max - z_min)),  f = (W/2) / tan(hfov/2),
//    principal point at the image centre (cx = (W-1)/2, integer pixel centres),
//    no distortion. The log-linear curve is an assumption; a calibration replaces it.
//    Defaults: Axis M5525-E, 1920x1080, 10x optical, 59.2 deg to 6.0 deg (plant.h ImagingModel).
//  - calibration table (FromTable): rows (zoom, fx, fy, cx, cy, k1, k2) at
//    increasing zoom with increasing focal length; between rows fx and fy are
//    interpolated in log space, the rest linearly; outside the table the end rows hold.
// ZoomForFocalLength is the inverse for fx, clamped to [min zoom, max zoom].
#pragma once

#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/bearing.h"

namespace plantshadow {

struct ZoomRow {
  double zoom = 1.0;
  Intrinsics intrinsics;
};

class ZoomModel {
 public:
  // Errors: non-positive sizes, fields of view outside (0, 180) deg, tele wider than wide.
  static Result<ZoomModel> FromFieldOfView(int width, int height, double hfov_wide_rad, double hfov_tele_rad,
                                           double min_zoom = 1.0, double max_zoom = 9999.0);
  // Errors: fewer than 2 rows, zoom or focal length not strictly increasing, bad intrinsics.
  static Result<ZoomModel> FromTable(std::vector<ZoomRow> rows);
  // The default of the virtual camera and of an uncalibrated M5525-E.
  static ZoomModel AxisM5525E();

  Intrinsics IntrinsicsAt(double zoom) const;
  double ZoomForFocalLength(double fx) const;
  double MinZoom() const { return rows_.front().zoom; }
  double MaxZoom() const { return rows_.back().zoom; }
  // The table's rows; for the field-of-view form its two end rows.
  const std::vector<ZoomRow>& rows() const { return rows_; }
  bool is_table() const { return table_; }

 private:
  ZoomModel() = default;
  std::vector<ZoomRow> rows_;
  bool table_ = false;
};

}  // namespace plantshadow
