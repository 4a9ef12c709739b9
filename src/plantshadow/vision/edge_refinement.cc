#include "plantshadow/vision/edge_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "plantshadow/core/error.h"

namespace plantshadow {
namespace {

// Bilinear value at (x, y), integer pixel centres, of the codes mapped through
// `lut` (the identity for the frame's own grey levels); false outside.
bool Sample(const cv::Mat& grey, const std::array<float, 256>& lut, double x, double y, double* value) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  if (x0 < 0 || y0 < 0 || x0 + 1 >= grey.cols || y0 + 1 >= grey.rows) return false;
  const double ax = x - fx, ay = y - fy;
  const unsigned char* r0 = grey.ptr<unsigned char>(y0);
  const unsigned char* r1 = grey.ptr<unsigned char>(y0 + 1);
  *value = (1 - ay) * ((1 - ax) * lut[r0[x0]] + ax * lut[r0[x0 + 1]]) +
           ay * ((1 - ax) * lut[r1[x0]] + ax * lut[r1[x0 + 1]]);
  return true;
}

const std::array<float, 256>& IdentityLut() {
  static const std::array<float, 256> lut = [] {
    std::array<float, 256> l{};
    for (size_t i = 0; i < l.size(); ++i) l[i] = static_cast<float>(i);
    return l;
  }();
  return lut;
}

struct Line {
  Eigen::Vector2d point;
  Eigen::Vector2d direction;  // unit
};

bool FitEdge(const cv::Mat& grey, const std::array<float, 256>& lut, const Eigen::Vector2d& p0,
             const Eigen::Vector2d& p1, double cell_px, double min_contrast, Line* line) {
  const std::array<float, 256>& codes = IdentityLut();
  const Eigen::Vector2d d = (p1 - p0).normalized();
  const Eigen::Vector2d n(-d.y(), d.x());
  const double length = (p1 - p0).norm();
  const double r = std::clamp(0.4 * cell_px, 0.75, 2.5);
  const double step = 0.125;
  const int half = static_cast<int>(std::ceil(r / step));
  std::vector<Eigen::Vector2d> points;
  const double t0 = 0.5 * cell_px, t1 = length - 0.5 * cell_px;
  const int count = std::max(2, static_cast<int>((t1 - t0) / 0.5));
  std::vector<double> profile(static_cast<size_t>(2 * half + 1));
  for (int i = 0; i <= count && t1 > t0; ++i) {
    const Eigen::Vector2d q = p0 + (t0 + (t1 - t0) * i / count) * d;
    bool inside = true;
    for (int j = -half; j <= half && inside; ++j) {
      const Eigen::Vector2d s = q + (j * step) * n;
      inside = Sample(grey, lut, s.x(), s.y(), &profile[static_cast<size_t>(j + half)]);
    }
    if (!inside) continue;
    double first = 0.0, last = 0.0;
    const Eigen::Vector2d s0 = q - (half * step) * n, s1 = q + (half * step) * n;
    if (!Sample(grey, codes, s0.x(), s0.y(), &first) || !Sample(grey, codes, s1.x(), s1.y(), &last)) continue;
    if (std::abs(last - first) < min_contrast) continue;
    double weight = 0, moment = 0;
    for (int j = -half; j < half; ++j) {
      const double g = std::abs(profile[static_cast<size_t>(j + half + 1)] - profile[static_cast<size_t>(j + half)]);
      const double s = (j + 0.5) * step;
      weight += g;
      moment += g * s;
    }
    if (weight <= 0) continue;
    points.push_back(q + (moment / weight) * n);
  }
  if (points.size() < 4) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  line->point = mean;
  line->direction = eig.eigenvectors().col(1).normalized();
  return true;
}

bool Intersect(const Line& a, const Line& b, Eigen::Vector2d* x) {
  Eigen::Matrix2d m;
  m.col(0) = a.direction;
  m.col(1) = -b.direction;
  if (std::abs(m.determinant()) < 1e-3) return false;
  const Eigen::Vector2d t = m.inverse() * (b.point - a.point);
  *x = a.point + t(0) * a.direction;
  return true;
}

}  // namespace

bool RefineQuadEdges(const cv::Mat& grey, int cells_across, std::array<Eigen::Vector2d, 4>& corners,
                     double min_contrast, const std::array<float, 256>* to_linear) {
  const std::array<float, 256>& lut = to_linear != nullptr ? *to_linear : IdentityLut();
  PS_CHECK(grey.type() == CV_8UC1, "RefineQuadEdges needs an 8-bit grey image");
  PS_CHECK(cells_across > 0, "cells_across must be positive");
  std::array<Eigen::Vector2d, 4> current = corners;
  for (int pass = 0; pass < 2; ++pass) {
    std::array<Line, 4> lines;
    for (size_t k = 0; k < 4; ++k) {
      const Eigen::Vector2d& p0 = current[k];
      const Eigen::Vector2d& p1 = current[(k + 1) % 4];
      const double cell_px = (p1 - p0).norm() / cells_across;
      if (!FitEdge(grey, lut, p0, p1, cell_px, min_contrast, &lines[k])) return false;
    }
    std::array<Eigen::Vector2d, 4> next;
    for (size_t k = 0; k < 4; ++k) {
      // Corner k joins edge k-1 (into k) and edge k (out of k).
      if (!Intersect(lines[(k + 3) % 4], lines[k], &next[k])) return false;
      if ((next[k] - corners[k]).norm() > 3.0) return false;  // refinement ran away: keep libapriltag's
    }
    current = next;
  }
  corners = current;
  return true;
}

}  // namespace plantshadow
