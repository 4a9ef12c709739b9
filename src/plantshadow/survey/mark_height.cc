#include "plantshadow/survey/mark_height.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "plantshadow/model/view_geometry.h"

namespace plantshadow {
namespace {

constexpr double kUnknownBatchSigma = 0.005;  // a printer's scale error, 0.1-0.5 % (DESIGN.md)
constexpr double kSquareFactor = 5.0;
constexpr double kSquareFloor = 0.005;

}  // namespace

Result<MeasuredQuad> TagRangeOf(const Observations& o, const TagObservation& t, const Eigen::Matrix3d& r_pc,
                                const Eigen::Vector3d& normal_in_plant, double quad_edge, double min_pixel_sigma) {
  std::array<Eigen::Vector3d, 4> corners;
  for (size_t c = 0; c < 4; ++c) corners[c] = TrueBearingOfPixel(o.axis_correction, t.reported, t.intrinsics, t.corners[c]);
  const Eigen::Vector3d centre = TrueBearingOfPixel(o.axis_correction, t.reported, t.intrinsics, t.centre);
  MeasuredQuad q;
  for (size_t c = 0; c < 4; ++c) q.edge_px += (t.corners[(c + 1) % 4] - t.corners[c]).norm() / 4.0;
  q.pixel_sigma = std::max(o.pixel_sigma, min_pixel_sigma);
  auto range = RangeFromQuad(corners, centre, (r_pc.transpose() * normal_in_plant).normalized(), quad_edge,
                             t.intrinsics.fx, q.pixel_sigma);
  if (!range.ok()) return range.error();
  q.range = *range;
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
