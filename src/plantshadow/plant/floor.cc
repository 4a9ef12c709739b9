#include "plantshadow/plant/floor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "plantshadow/core/error.h"
#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

struct LimitRow {
  std::array<double, 5> distance;  // m
  std::array<double, 5> limit;     // m
};
// DIN 18202 Table 3 (see floor.h).
constexpr LimitRow kRow3{{0.1, 1.0, 4.0, 10.0, 15.0}, {0.002, 0.004, 0.010, 0.012, 0.015}};
constexpr LimitRow kRow4{{0.1, 1.0, 4.0, 10.0, 15.0}, {0.001, 0.003, 0.009, 0.012, 0.015}};

double Interpolate(const LimitRow& row, double d) {
  if (d <= row.distance[0]) return row.limit[0] * d / row.distance[0];
  for (size_t i = 1; i < row.distance.size(); ++i) {
    if (d <= row.distance[i]) {
      const double t = (d - row.distance[i - 1]) / (row.distance[i] - row.distance[i - 1]);
      return row.limit[i - 1] + t * (row.limit[i] - row.limit[i - 1]);
    }
  }
  return row.limit.back();
}

constexpr int kWaves = 48;
constexpr int kChordsPerDistance = 800;

}  // namespace

const char* ToString(FloorTolerance tolerance) {
  switch (tolerance) {
    case FloorTolerance::kFlat:
      return "flat";
    case FloorTolerance::kDin18202Row3:
      return "din18202-row3";
    case FloorTolerance::kDin18202Row4:
      return "din18202-row4";
  }
  return "flat";
}

std::vector<std::string> FloorToleranceNames() { return {"flat", "din18202-row3", "din18202-row4"}; }

std::optional<FloorTolerance> ParseFloorTolerance(const std::string& name) {
  for (FloorTolerance t : {FloorTolerance::kFlat, FloorTolerance::kDin18202Row3, FloorTolerance::kDin18202Row4})
    if (name == ToString(t)) return t;
  return std::nullopt;
}

double FlatnessLimit(FloorTolerance tolerance, double distance) {
  PS_CHECK(std::isfinite(distance) && distance >= 0.0, "FlatnessLimit: distance must be finite and >= 0");
  switch (tolerance) {
    case FloorTolerance::kFlat:
      return 0.0;
    case FloorTolerance::kDin18202Row3:
      return Interpolate(kRow3, distance);
    case FloorTolerance::kDin18202Row4:
      return Interpolate(kRow4, distance);
  }
  return 0.0;
}

double FloorField::RawHeight(const Eigen::Vector2d& p) const {
  double h = 0.0;
  for (const Wave& w : waves_) h += w.amplitude * std::cos(w.k.dot(p) + w.phase);
  return h;
}

double FloorField::HeightAt(double x, double y) const {
  PS_CHECK(std::isfinite(x) && std::isfinite(y), "FloorField::HeightAt: finite coordinates");
  if (waves_.empty()) return 0.0;
  return scale_ * RawHeight({x, y}) - offset_;
}

FloorField FloorField::Make(const FloorTruthSpec& spec, double length, double width) {
  PS_CHECK(length > 0.0 && width > 0.0 && spec.fill > 0.0 && spec.fill <= 1.0, "FloorField::Make: bad spec");
  FloorField f;
  if (spec.tolerance == FloorTolerance::kFlat) return f;
  std::mt19937 rng(spec.seed * 2654435761u + 97u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double lambda_min = 1.5;
  const double lambda_max = 1.5 * std::max(length, width);
  for (int i = 0; i < kWaves; ++i) {
    const double lambda = lambda_min * std::pow(lambda_max / lambda_min, unit(rng));
    const double direction = 2.0 * kPi * unit(rng);
    Wave w;
    w.k = (2.0 * kPi / lambda) * Eigen::Vector2d(std::cos(direction), std::sin(direction));
    w.phase = 2.0 * kPi * unit(rng);
    w.amplitude = lambda;
    f.waves_.push_back(w);
  }
  // Scale: the worst sampled Stichmaß of each tabled distance that fits in the hall.
  double ratio = 0.0;
  const double diagonal = std::hypot(length, width);
  for (double d : {1.0, 4.0, 10.0, 15.0}) {
    if (d > 0.9 * diagonal) continue;
    double worst = 0.0;
    for (int c = 0; c < kChordsPerDistance; ++c) {
      Eigen::Vector2d a, b;
      do {
        a = {length * unit(rng), width * unit(rng)};
        const double phi = 2.0 * kPi * unit(rng);
        b = a + d * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      } while (b.x() < 0.0 || b.x() > length || b.y() < 0.0 || b.y() > width);
      const double ha = f.RawHeight(a);
      const double hb = f.RawHeight(b);
      for (double t : {0.2, 0.35, 0.5, 0.65, 0.8})
        worst = std::max(worst, std::abs(f.RawHeight(a + t * (b - a)) - ((1.0 - t) * ha + t * hb)));
    }
    ratio = std::max(ratio, worst / FlatnessLimit(spec.tolerance, d));
  }
  // And its whole range: within twice the 15 m limit (a tilt has no Stichmaß, but a
  // floor tilted by centimetres is no finished floor; issue 14's example: 0 .. 24 mm).
  double lo = 1e300, hi = -1e300;
  for (double x = 0.0; x <= length; x += 0.5)
    for (double y = 0.0; y <= width; y += 0.5) {
      const double h = f.RawHeight({x, y});
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
  ratio = std::max(ratio, (hi - lo) / (2.0 * FlatnessLimit(spec.tolerance, 15.0)));
  f.scale_ = ratio > 0.0 ? spec.fill / ratio : 0.0;
  f.worst_ratio_ = ratio > 0.0 ? spec.fill : 0.0;
  // Mean 0 over the hall (a 0.5 m grid).
  double sum = 0.0;
  int n = 0;
  for (double x = 0.25; x < length; x += 0.5)
    for (double y = 0.25; y < width; y += 0.5, ++n) sum += f.scale_ * f.RawHeight({x, y});
  f.offset_ = n > 0 ? sum / n : 0.0;
  return f;
}

namespace {

// Bilinear in a grid, clamped to its edges; `outside` is the distance from (x, y) to the grid.
double GridHeight(const FloorGrid& g, double x, double y, double* outside) {
  const double u = (x - g.x0) / g.spacing;
  const double v = (y - g.y0) / g.spacing;
  const double uc = std::clamp(u, 0.0, static_cast<double>(g.nx - 1));
  const double vc = std::clamp(v, 0.0, static_cast<double>(g.ny - 1));
  *outside = g.spacing * std::hypot(u - uc, v - vc);
  const int i = std::min(static_cast<int>(std::floor(uc)), std::max(0, g.nx - 2));
  const int j = std::min(static_cast<int>(std::floor(vc)), std::max(0, g.ny - 2));
  const int i1 = std::min(i + 1, g.nx - 1);
  const int j1 = std::min(j + 1, g.ny - 1);
  const double s = uc - i;
  const double t = vc - j;
  auto h = [&](int a, int b) { return g.heights[static_cast<size_t>(b) * static_cast<size_t>(g.nx) + static_cast<size_t>(a)]; };
  return (1 - s) * (1 - t) * h(i, j) + s * (1 - t) * h(i1, j) + (1 - s) * t * h(i, j1) + s * t * h(i1, j1);
}

}  // namespace

FloorHeightPrior FloorKnowledge::PriorAt(double x, double y) const {
  PS_CHECK(std::isfinite(x) && std::isfinite(y), "FloorKnowledge::PriorAt: finite coordinates");
  FloorHeightPrior prior;
  auto interpolation_sigma = [&](double distance) {
    return sigma ? *sigma : 0.5 * FlatnessLimit(tolerance, distance);
  };
  if (survey_grid) {
    double outside = 0.0;
    prior.height = GridHeight(*survey_grid, x, y, &outside);
    const double s = interpolation_sigma(survey_grid->spacing + outside);
    prior.sigma = std::sqrt(survey_sigma * survey_sigma + s * s);
  } else if (!survey_points.empty()) {
    double weights = 0.0;
    double weighted = 0.0;
    double nearest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : survey_points) {
      const double d = std::hypot(x - p.x(), y - p.y());
      nearest = std::min(nearest, d);
      if (d < 1e-9) {
        weights = 1.0;
        weighted = p.z();
        break;
      }
      weights += 1.0 / (d * d);
      weighted += p.z() / (d * d);
    }
    prior.height = weighted / weights;
    const double s = interpolation_sigma(2.0 * nearest);
    prior.sigma = std::sqrt(survey_sigma * survey_sigma + s * s);
  } else {
    prior.sigma = sigma ? *sigma : 0.5 * FlatnessLimit(tolerance, 15.0);
  }
  return prior;
}

double FloorKnowledge::DepthAllowance() const {
  double surveyed = 0.0;
  for (const Eigen::Vector3d& p : survey_points) surveyed = std::max(surveyed, std::abs(p.z()));
  if (survey_grid)
    for (double h : survey_grid->heights) surveyed = std::max(surveyed, std::abs(h));
  const double unsurveyed = sigma ? *sigma : 0.5 * FlatnessLimit(tolerance, 15.0);
  return surveyed + 3.0 * unsurveyed;
}

}  // namespace plantshadow
