#include "plantshadow/survey/mark_height.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "plantshadow/model/view_geometry.h"

namespace plantshadow {
namespace {

constexpr double kUnknownBatchSigma = 0.005;  // a printer's scale error, 0.1-0.5 % (DESIGN.md)
constexpr double kSquareFactor = 5.0;
constexpr double kSquareFloor = 0.005;

// σ of the range from the quad's four edge lines, each fitted to its edge with
// samples of equal noise: a line of image length L has its midpoint offset σ
// k / sqrt(L) and its angle σ k sqrt(12) / L^1.5 (a straight-line fit), so its
// ends are 2 k / sqrt(L) off; k puts the ends of an edge of the quad's mean
// length at `pixel_sigma`. The corners are the lines' intersections, and the
// range's derivative by each line's offset and angle is taken numerically. For
// a tag seen face-on this is less than the per-corner model (pixel_sigma per
// corner coordinate), which TagRangeOf keeps as the floor; for one seen
// obliquely, with short edges meeting at sharp image angles, it is more
// (1.2-3 x at 75 deg off the nadir: mark_height_test.cc, learning-factory).
// `range` is range_of(px), which the caller has.
double RangeSigmaFromEdgeLines(const std::array<Eigen::Vector2d, 4>& px, double range, double mean_edge,
                               double pixel_sigma,
                               const std::function<double(const std::array<Eigen::Vector2d, 4>&)>& range_of) {
  struct Line {
    Eigen::Vector2d point, direction;
  };
  std::array<Line, 4> lines;  // line i runs from corner i to corner i + 1
  std::array<double, 4> length{};
  for (size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d d = px[(i + 1) % 4] - px[i];
    length[i] = d.norm();
    if (!(length[i] > 1e-6)) return std::numeric_limits<double>::infinity();
    lines[i] = {0.5 * (px[i] + px[(i + 1) % 4]), d / length[i]};
  }
  auto corners_of = [](const std::array<Line, 4>& l, std::array<Eigen::Vector2d, 4>* out) {
    for (size_t c = 0; c < 4; ++c) {  // corner c: the end of line c - 1 and the start of line c
      const Line& a = l[(c + 3) % 4];
      const Line& b = l[c];
      Eigen::Matrix2d m;
      m << a.direction, -b.direction;
      if (std::abs(m.determinant()) < 1e-12) return false;
      const Eigen::Vector2d st = m.colPivHouseholderQr().solve(b.point - a.point);
      (*out)[c] = a.point + st.x() * a.direction;
    }
    return true;
  };
  const double k = 0.5 * pixel_sigma * std::sqrt(mean_edge);
  double variance = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    const double sigma_offset = k / std::sqrt(length[i]);
    const double sigma_angle = k * std::sqrt(12.0) / std::pow(length[i], 1.5);
    for (int which = 0; which < 2; ++which) {
      std::array<Line, 4> moved = lines;
      const double step = 0.01;  // of σ: the range is smooth in the lines
      const Eigen::Vector2d normal(-lines[i].direction.y(), lines[i].direction.x());
      if (which == 0) {
        moved[i].point += step * sigma_offset * normal;
      } else {
        moved[i].direction = Eigen::Rotation2Dd(step * sigma_angle) * lines[i].direction;
      }
      std::array<Eigen::Vector2d, 4> c;
      if (!corners_of(moved, &c)) return std::numeric_limits<double>::infinity();
      const double dr = (range_of(c) - range) / step;  // the range's change for 1 σ of this parameter
      variance += dr * dr;
    }
  }
  return std::sqrt(variance);
}

}  // namespace

Result<MeasuredQuad> TagRangeOf(const Observations& o, const TagObservation& t, const Eigen::Matrix3d& r_pc,
                                const Eigen::Vector3d& normal_in_plant, double quad_edge, double min_pixel_sigma) {
  std::array<Eigen::Vector3d, 4> corners;
  for (size_t c = 0; c < 4; ++c) corners[c] = TrueBearingOfPixel(o.axis_correction, t.reported, t.intrinsics, t.corners[c]);
  const Eigen::Vector3d centre = TrueBearingOfPixel(o.axis_correction, t.reported, t.intrinsics, t.centre);
  MeasuredQuad q;
  for (size_t c = 0; c < 4; ++c) q.edge_px += (t.corners[(c + 1) % 4] - t.corners[c]).norm() / 4.0;
  q.pixel_sigma = std::max(o.pixel_sigma, min_pixel_sigma);
  const Eigen::Vector3d normal = (r_pc.transpose() * normal_in_plant).normalized();
  auto range = RangeFromQuad(corners, centre, normal, quad_edge, t.intrinsics.fx, q.pixel_sigma);
  if (!range.ok()) return range.error();
  q.range = *range;
  const auto range_of = [&](const std::array<Eigen::Vector2d, 4>& px) {
    std::array<Eigen::Vector3d, 4> bearings;
    for (size_t c = 0; c < 4; ++c) bearings[c] = TrueBearingOfPixel(o.axis_correction, t.reported, t.intrinsics, px[c]);
    auto r = RangeFromQuad(bearings, centre, normal, quad_edge, t.intrinsics.fx, 0.0);
    return r.ok() ? r->range : std::numeric_limits<double>::quiet_NaN();
  };
  const double sigma = RangeSigmaFromEdgeLines(t.corners, q.range.range, q.edge_px, q.pixel_sigma, range_of);
  // Never below the corner model; a degenerate quad (NaN or infinite σ) keeps the corner model's.
  if (std::isfinite(sigma)) q.range.relative_sigma = std::max(q.range.relative_sigma, sigma / q.range.range);
  return q;
}

bool QuadIsSquare(const MeasuredQuad& q) {
  const double expected = q.edge_px > 0 ? q.pixel_sigma / q.edge_px : 1.0;
  return q.range.shape_residual <= std::max(kSquareFactor * expected, kSquareFloor);
}

PrintScaleCalibration CalibratePrintScale(const std::vector<LandmarkRange>& landmarks, double print_scale_sigma) {
  struct Item {
    const LandmarkRange* l;
    double k, var;
  };
  PrintScaleCalibration out;
  std::vector<Item> items;
  for (const LandmarkRange& l : landmarks) {
    if (!QuadIsSquare(l.quad)) {
      out.messages.push_back("landmark " + l.id + ": its quad is not square; not used for the print scale");
      continue;
    }
    const double rel = l.quad.range.relative_sigma;
    const double survey = l.survey_sigma / l.true_range;
    items.push_back({&l, l.quad.range.range / l.true_range, rel * rel + survey * survey + print_scale_sigma * print_scale_sigma});
  }
  auto mean = [&](const std::vector<Item>& use, double* sigma) {
    double info = 0.0, sum = 0.0;
    for (const Item& i : use) {
      info += 1.0 / i.var;
      sum += i.k / i.var;
    }
    *sigma = std::sqrt(1.0 / info);
    return sum / info;
  };
  if (items.empty()) {
    out.messages.push_back("no landmark quad to calibrate the print scale; assumed 1 ± 0.5 %");
    out.sigma = kUnknownBatchSigma;
    return out;
  }
  // Rejection about the median (a bumped or misread landmark cannot drag it).
  std::vector<double> ks;
  for (const Item& i : items) ks.push_back(i.k);
  std::nth_element(ks.begin(), ks.begin() + static_cast<long>(ks.size() / 2), ks.end());
  const double k = ks[ks.size() / 2];
  std::vector<Item> kept;
  for (const Item& i : items) {
    if (items.size() >= 3 && std::abs(i.k - k) > 3.0 * std::sqrt(i.var)) {
      out.messages.push_back("landmark " + i.l->id + ": its range disagrees with the others; not used for the print scale");
      continue;
    }
    kept.push_back(i);
  }
  if (kept.empty()) kept = items;
  out.factor = mean(kept, &out.sigma);
  out.landmarks = static_cast<int>(kept.size());
  return out;
}

MarkRange ScaledRange(const MeasuredQuad& q, const PrintScaleCalibration& scale, double print_scale_sigma) {
  MarkRange out;
  out.range = q.range.range / scale.factor;
  const double rel_k = scale.sigma / scale.factor;
  const double rel = q.range.relative_sigma;
  out.sigma = out.range * std::sqrt(rel * rel + print_scale_sigma * print_scale_sigma + rel_k * rel_k);
  return out;
}

HeightCheck CheckHeight(double measured, double sigma_measured, double planned, double sigma_planned) {
  HeightCheck c;
  c.difference = measured - planned;
  c.sigma = std::hypot(sigma_measured, sigma_planned);
  c.off_plan = std::abs(c.difference) > 3.0 * c.sigma;
  return c;
}

std::string HeightMessage(const std::string& facility, const HeightCheck& c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s stands %.0f ± %.0f mm %s than planned", facility.c_str(), std::abs(c.difference) * 1e3,
                c.sigma * 1e3, c.difference > 0 ? "higher" : "lower");
  return buf;
}

}  // namespace plantshadow
