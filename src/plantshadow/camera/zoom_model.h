// ZoomModel: camera zoom steps -> pinhole intrinsics (geometry/bearing.h).
//
// Two forms:
//  - field of view (FromFieldOfView): the lens' horizontal field of view at the
//    wide and tele ends, focal length (magnification) linear in the zoom step between them,
//      f(z) = f_wide + (f_tele - f_wide) (z - z_min) / (z_max - z_min),  f = (W/2) / tan(hfov/2),
//    principal point at the image centre (cx = (W-1)/2, integer pixel centres),
//    no distortion. Defaults: Axis M5525-E, 1920x1080, 10x optical, 59.2 deg to 6.0 deg
//    (plant.h ImagingModel).
//    Why linear: Axis documents no curve, but a published step table of the AXIS Q6075-E
//    (40x optical) has 2x..12x at steps 257, 513, ..., 2820, i.e. step = 1 + 256.4 (M - 1),
//    which is 9999 at 40x: steps linear in magnification (github ojasvi264/
//    Camera-Control-PTZ-Limit, app/Helpers/ZoomValueHelper.php). On the 10x M5525-E that
//    makes the paper's rough-scan zoom of 2222 steps 3x of the nominal 10x (1 + 9998 * 2/9 =
//    2222.8; 3.19x of the 10.84x that the datasheet's fields of view give), a round figure
//    that a log-linear curve (1.7x there) would not give. A calibration (calibrate zoom)
//    replaces the assumption for a real camera.
//  - calibration table (FromTable): rows (zoom, fx, fy, cx, cy, k1, k2) at
//    increasing zoom with increasing focal length; between rows every value is
//    interpolated linearly; outside the table the end rows hold.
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
