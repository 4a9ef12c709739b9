#include "plantshadow/flow/rtls_transform.h"

#include <charconv>
#include <cmath>

#include <Eigen/Geometry>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

std::string_view TrimSpec(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> Split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    const size_t end = s.find(sep, start);
    out.push_back(TrimSpec(s.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

bool ToDouble(std::string_view s, double* v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(*v);
}

}  // namespace

Eigen::Vector2d Similarity2d::operator*(const Eigen::Vector2d& x) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return scale * Eigen::Vector2d(c * x.x() - s * x.y(), s * x.x() + c * x.y()) + translation;
}

Similarity2d Inverse(const Similarity2d& a_from_b) {
  Similarity2d b_from_a;
  b_from_a.scale = 1.0 / a_from_b.scale;
  b_from_a.yaw = -a_from_b.yaw;
  Similarity2d rot = b_from_a;
  rot.translation.setZero();
  b_from_a.translation = -(rot * a_from_b.translation);
  return b_from_a;
}

Result<TransformFit> FitPlantFromRtls(const std::vector<FitPoint>& points, bool estimate_scale) {
  if (points.size() < 2) {
    return MakeError(ErrorCode::kDegenerate, "RTLS transform fit: need at least 2 known points, got " +
                                                 std::to_string(points.size()));
  }
  Eigen::Vector2d mean_r = Eigen::Vector2d::Zero(), mean_p = Eigen::Vector2d::Zero();
  for (const FitPoint& q : points) {
    if (!q.in_rtls.allFinite() || !q.in_plant.allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument, "RTLS transform fit: point '" + q.name + "' is not finite");
    }
    mean_r += q.in_rtls;
    mean_p += q.in_plant;
  }
  const double n = static_cast<double>(points.size());
  mean_r /= n;
  mean_p /= n;
  double var_r = 0.0, dot = 0.0, cross = 0.0;
  for (const FitPoint& q : points) {
    const Eigen::Vector2d a = q.in_rtls - mean_r, b = q.in_plant - mean_p;
    var_r += a.squaredNorm();
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
  }
  if (std::sqrt(var_r / n) < 1e-3) {
    return MakeError(ErrorCode::kDegenerate,
                     "RTLS transform fit: the RTLS positions of the known points all lie at one place "
                     "(spread < 1 mm); the rotation is undetermined");
  }
  const double magnitude = std::hypot(dot, cross);
  if (magnitude < 1e-9 * var_r) {
    return MakeError(ErrorCode::kDegenerate,
                     "RTLS transform fit: the plant positions of the known points all lie at one place; "
                     "the rotation is undetermined");
  }
  // Umeyama (1991), least-squares similarity between the two point sets (Eigen's implementation;
  // dynamic sizes: GCC 12 reports a false stringop-overread in the fixed 2-row instantiation).
  Eigen::MatrixXd rtls(2, points.size()), plant(2, points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    rtls.col(static_cast<Eigen::Index>(i)) = points[i].in_rtls;
    plant.col(static_cast<Eigen::Index>(i)) = points[i].in_plant;
  }
  const Eigen::MatrixXd m = Eigen::umeyama(rtls, plant, estimate_scale);
  TransformFit fit;
  fit.points = static_cast<int>(points.size());
  fit.plant_from_rtls.yaw = std::atan2(m(1, 0), m(0, 0));
  fit.plant_from_rtls.scale = estimate_scale ? std::hypot(m(0, 0), m(1, 0)) : 1.0;
  fit.plant_from_rtls.translation = Eigen::Vector2d(m(0, 2), m(1, 2));
  double sum2 = 0.0;
  for (const FitPoint& q : points) {
    const double r = (fit.plant_from_rtls * q.in_rtls - q.in_plant).norm();
    sum2 += r * r;
    if (r >= fit.max_residual) {
      fit.max_residual = r;
      fit.worst_point = q.name;
    }
  }
  fit.rms_residual = std::sqrt(sum2 / n);
  return fit;
}

Result<Similarity2d> ParseTransformSpec(std::string_view spec) {
  const std::vector<std::string_view> parts = Split(spec, ',');
  if (parts.size() != 3 && parts.size() != 4) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "--transform: expected x,y,yaw_deg[,scale] (metres, degrees), got '" + std::string(spec) + "'");
  }
  double v[4] = {0.0, 0.0, 0.0, 1.0};
  const char* names[4] = {"x", "y", "yaw_deg", "scale"};
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!ToDouble(parts[i], &v[i])) {
      return MakeError(ErrorCode::kInvalidArgument, std::string("--transform: ") + names[i] +
                                                        ": expected a finite number, got '" + std::string(parts[i]) + "'");
    }
  }
  if (v[3] <= 0.0) return MakeError(ErrorCode::kInvalidArgument, "--transform: scale must be > 0");
  Similarity2d t;
  t.translation = {v[0], v[1]};
  t.yaw = DegToRad(v[2]);
  t.scale = v[3];
  return t;
}

Result<std::vector<FitPoint>> ParseFitPointsCsv(std::string_view text, const std::string& source) {
  std::vector<FitPoint> points;
  size_t pos = 0;
  int line_no = 0;
  bool header = false;
  int col[5] = {-1, -1, -1, -1, -1};
  const char* names[5] = {"name", "rtls_x", "rtls_y", "plant_x", "plant_y"};
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = TrimSpec(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> f = Split(line, ',');
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (!header) {
      header = true;
      for (size_t i = 0; i < f.size(); ++i) {
        for (int k = 0; k < 5; ++k) {
          if (f[i] == names[k]) col[k] = static_cast<int>(i);
        }
      }
      for (int k = 0; k < 5; ++k) {
        if (col[k] < 0) {
          return MakeError(ErrorCode::kParse, where + "header: missing column '" + names[k] +
                                                  "' (expected name,rtls_x,rtls_y,plant_x,plant_y)");
        }
      }
      continue;
    }
    FitPoint p;
    double v[5] = {};
    for (int k = 0; k < 5; ++k) {
      if (static_cast<size_t>(col[k]) >= f.size()) {
        return MakeError(ErrorCode::kParse, where + "missing field " + names[k]);
      }
      if (k > 0 && !ToDouble(f[static_cast<size_t>(col[k])], &v[k])) {
        return MakeError(ErrorCode::kParse, where + names[k] + ": expected a finite number in metres, got '" +
                                                std::string(f[static_cast<size_t>(col[k])]) + "'");
      }
    }
    p.name = std::string(f[static_cast<size_t>(col[0])]);
    p.in_rtls = {v[1], v[2]};
    p.in_plant = {v[3], v[4]};
    points.push_back(std::move(p));
  }
  if (!header) return MakeError(ErrorCode::kParse, source + ": empty file: expected a header name,rtls_x,rtls_y,plant_x,plant_y");
  return points;
}

void TransformTrace(const Similarity2d& plant_from_rtls, RtlsTrace* trace) {
  if (plant_from_rtls.IsIdentity()) return;
  for (TagTrack& track : trace->tracks) {
    for (RtlsSample& s : track.samples) {
      const Eigen::Vector2d p = plant_from_rtls * Eigen::Vector2d(s.x, s.y);
      s.x = p.x();
      s.y = p.y();
    }
  }
}

}  // namespace plantshadow
