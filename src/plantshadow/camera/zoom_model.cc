#include "plantshadow/camera/zoom_model.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "plantshadow/core/units.h"

namespace plantshadow {

Result<ZoomModel> ZoomModel::FromFieldOfView(int width, int height, double hfov_wide_rad, double hfov_tele_rad,
                                              double min_zoom, double max_zoom) {
  if (width <= 0 || height <= 0)
    return MakeError(ErrorCode::kInvalidArgument, "zoom model: image width and height must be > 0 pixels");
  if (!(hfov_wide_rad > 0.0 && hfov_wide_rad < kPi) || !(hfov_tele_rad > 0.0 && hfov_tele_rad <= hfov_wide_rad))
    return MakeError(ErrorCode::kInvalidArgument,
                     "zoom model: need 0 < tele field of view <= wide field of view < 180 deg (got " +
                         std::to_string(RadToDeg(hfov_wide_rad)) + " and " + std::to_string(RadToDeg(hfov_tele_rad)) +
                         ")");
  if (!(min_zoom < max_zoom) || !std::isfinite(min_zoom) || !std::isfinite(max_zoom))
    return MakeError(ErrorCode::kInvalidArgument, "zoom model: need min zoom < max zoom");
  ZoomModel m;
  for (auto [zoom, hfov] : {std::pair{min_zoom, hfov_wide_rad}, {max_zoom, hfov_tele_rad}}) {
    m.rows_.push_back({zoom, Intrinsics::CentredPinhole(0.5 * width / std::tan(0.5 * hfov), width, height)});
  }
  return m;
}

Result<ZoomModel> ZoomModel::FromTable(std::vector<ZoomRow> rows) {
  if (rows.size() < 2) return MakeError(ErrorCode::kInvalidArgument, "zoom table: needs at least 2 rows");
  for (size_t i = 0; i < rows.size(); ++i) {
    const Status ok = rows[i].intrinsics.Check();
    if (!ok.ok()) return ok.error().WithContext("zoom table row " + std::to_string(i + 1));
    if (i > 0 && !(rows[i].zoom > rows[i - 1].zoom && rows[i].intrinsics.fx > rows[i - 1].intrinsics.fx))
      return MakeError(ErrorCode::kInvalidArgument, "zoom table row " + std::to_string(i + 1) +
                                                        ": zoom and focal length must increase from row to row");
    if (i > 0 && (rows[i].intrinsics.width != rows[0].intrinsics.width ||
                  rows[i].intrinsics.height != rows[0].intrinsics.height))
      return MakeError(ErrorCode::kInvalidArgument,
                       "zoom table row " + std::to_string(i + 1) + ": every row needs the same image size");
  }
  ZoomModel m;
  m.rows_ = std::move(rows);
  m.table_ = true;
  return m;
}

ZoomModel ZoomModel::AxisM5525E() {
  return *FromFieldOfView(1920, 1080, DegToRad(59.2), DegToRad(6.0));
}

Intrinsics ZoomModel::IntrinsicsAt(double zoom) const {
  const double z = std::clamp(zoom, MinZoom(), MaxZoom());
  size_t i = 1;
  while (i + 1 < rows_.size() && rows_[i].zoom < z) ++i;
  const ZoomRow& a = rows_[i - 1];
  const ZoomRow& b = rows_[i];
  const double t = (z - a.zoom) / (b.zoom - a.zoom);
  auto lin = [t](double u, double v) { return u + t * (v - u); };
  Intrinsics k = a.intrinsics;
  k.fx = lin(a.intrinsics.fx, b.intrinsics.fx);
  k.fy = lin(a.intrinsics.fy, b.intrinsics.fy);
  k.cx = lin(a.intrinsics.cx, b.intrinsics.cx);
  k.cy = lin(a.intrinsics.cy, b.intrinsics.cy);
  k.k1 = lin(a.intrinsics.k1, b.intrinsics.k1);
  k.k2 = lin(a.intrinsics.k2, b.intrinsics.k2);
  return k;
}

double ZoomModel::ZoomForFocalLength(double fx) const {
  if (fx <= rows_.front().intrinsics.fx) return MinZoom();
  if (fx >= rows_.back().intrinsics.fx) return MaxZoom();
  size_t i = 1;
  while (rows_[i].intrinsics.fx < fx) ++i;
  const ZoomRow& a = rows_[i - 1];
  const ZoomRow& b = rows_[i];
  const double t = (fx - a.intrinsics.fx) / (b.intrinsics.fx - a.intrinsics.fx);
  return a.zoom + t * (b.zoom - a.zoom);
}

}  // namespace plantshadow
