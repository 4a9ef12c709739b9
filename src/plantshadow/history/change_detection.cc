#include "plantshadow/history/change_detection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "plantshadow/core/units.h"

namespace plantshadow {

Status ChangeOptions::Check() const {
  if (!(min_translation >= 0.0) || !std::isfinite(min_translation))
    return MakeError(ErrorCode::kInvalidArgument, "change detection: min_translation must be >= 0 metres");
  if (!(min_rotation >= 0.0) || !std::isfinite(min_rotation))
    return MakeError(ErrorCode::kInvalidArgument, "change detection: min_rotation must be >= 0 radians");
  if (!(sigma_factor > 0.0) || !std::isfinite(sigma_factor))
    return MakeError(ErrorCode::kInvalidArgument, "change detection: sigma_factor must be > 0");
  if (!(landmark_residual_sigma > 0.0) || !(landmark_growth >= 1.0))
    return MakeError(ErrorCode::kInvalidArgument,
                     "change detection: landmark_residual_sigma must be > 0 and landmark_growth >= 1");
  return Status::Ok();
}

const char* ToString(ChangeKind kind) {
  switch (kind) {
    case ChangeKind::kUnchanged: return "unchanged";
    case ChangeKind::kMoved: return "moved";
    case ChangeKind::kRotated: return "rotated";
    case ChangeKind::kMovedAndRotated: return "moved+rotated";
    case ChangeKind::kAppeared: return "appeared";
    case ChangeKind::kDisappeared: return "disappeared";
    case ChangeKind::kNotSeen: return "not seen";
  }
  return "unchanged";
}

int ChangeReport::ChangedCount() const {
  return static_cast<int>(std::count_if(facilities.begin(), facilities.end(), [](const FacilityChange& c) { return c.Changed(); }));
}

const FacilityChange* ChangeReport::Find(const std::string& id) const {
  for (const auto& f : facilities)
    if (f.id == id) return &f;
  return nullptr;
}

Result<ChangeReport> DetectChanges(const Shadow& before, const Shadow& after, const ChangeOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  ChangeReport report;
  report.options = options;
  report.before_time = before.captured_at;
  report.after_time = after.captured_at;
  std::map<std::string, std::pair<const FacilityResult*, const FacilityResult*>> by_id;
  for (const auto& f : before.facilities) by_id[f.id].first = &f;
  for (const auto& f : after.facilities) by_id[f.id].second = &f;
  for (const auto& [id, pair] : by_id) {
    const auto [b, a] = pair;
    FacilityChange c;
    c.id = id;
    c.name = a ? a->name : b->name;
    c.has_before = b && b->found;
    c.has_after = a && a->found;
    if (c.has_before) c.before = b->plant_from_facility;
    if (c.has_after) c.after = a->plant_from_facility;
    if (c.has_before && c.has_after) {
      const Eigen::Vector2d d = (a->plant_from_facility.position - b->plant_from_facility.position).head<2>();
      const Eigen::Matrix2d cov = b->covariance.topLeftCorner<2, 2>() + a->covariance.topLeftCorner<2, 2>();
      c.translation = d.norm();
      if (c.translation > 0.0) {
        const Eigen::Vector2d u = d / c.translation;
        c.translation_sigma = std::sqrt(std::max(0.0, u.dot(cov * u)));
      } else {
        c.translation_sigma = std::sqrt(std::max({0.0, cov(0, 0), cov(1, 1)}));
      }
      c.rotation = WrapAngle(a->plant_from_facility.yaw - b->plant_from_facility.yaw);
      c.rotation_sigma = std::sqrt(std::max(0.0, b->covariance(2, 2) + a->covariance(2, 2)));
      c.moved = c.translation > std::max(options.min_translation, options.sigma_factor * c.translation_sigma);
      c.rotated = std::abs(c.rotation) > std::max(options.min_rotation, options.sigma_factor * c.rotation_sigma);
      c.kind = c.moved && c.rotated ? ChangeKind::kMovedAndRotated
               : c.moved            ? ChangeKind::kMoved
               : c.rotated          ? ChangeKind::kRotated
                                    : ChangeKind::kUnchanged;
    } else if (c.has_after) {
      c.kind = ChangeKind::kAppeared;
    } else if (c.has_before) {
      c.kind = ChangeKind::kDisappeared;
    } else {
      c.kind = ChangeKind::kNotSeen;
    }
    report.facilities.push_back(c);
  }
  std::map<std::string, const LandmarkResult*> landmarks_before;
  for (const auto& l : before.landmarks) landmarks_before[l.id] = &l;
  for (const auto& l : after.landmarks) {
    auto it = landmarks_before.find(l.id);
    if (it == landmarks_before.end() || !it->second->found || !l.found) continue;
    const LandmarkResult& b = *it->second;
    LandmarkChange lc;
    lc.id = l.id;
    lc.tag_id = l.tag_id;
    lc.normalized_residual_before = b.normalized_residual;
    lc.normalized_residual_after = l.normalized_residual;
    lc.rejected_before = b.rejected;
    lc.rejected_after = l.rejected;
    if (l.rejected && !b.rejected) {
      lc.reason = "rejected by the resection now, used before";
    } else if (!l.rejected && l.normalized_residual > options.landmark_residual_sigma &&
               l.normalized_residual > options.landmark_growth * b.normalized_residual) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "residual grew from %.1f to %.1f sigma", b.normalized_residual,
                    l.normalized_residual);
      lc.reason = buf;
    } else {
      continue;
    }
    report.possibly_bumped_landmarks.push_back(lc);
  }
  return report;
}

namespace {
nlohmann::json PoseJson(const PlanarPose& p) {
  return {{"x", p.position.x()}, {"y", p.position.y()}, {"yaw_deg", RadToDeg(p.yaw)}};
}
}  // namespace

std::string ChangeReportToJson(const ChangeReport& r) {
  nlohmann::json j;
  j["before_capture"] = r.before_capture;
  j["after_capture"] = r.after_capture;
  j["before_time"] = r.before_time;
  j["after_time"] = r.after_time;
  j["rule"] = {{"min_translation_mm", 1000.0 * r.options.min_translation},
               {"min_rotation_deg", RadToDeg(r.options.min_rotation)},
               {"sigma_factor", r.options.sigma_factor}};
  j["changed"] = r.ChangedCount();
  j["facilities"] = nlohmann::json::array();
  for (const auto& c : r.facilities) {
    nlohmann::json f = {{"id", c.id},
                        {"name", c.name},
                        {"change", ToString(c.kind)},
                        {"moved", c.moved},
                        {"rotated", c.rotated}};
    if (c.has_before) f["before"] = PoseJson(c.before);
    if (c.has_after) f["after"] = PoseJson(c.after);
    if (c.has_before && c.has_after) {
      f["translation_mm"] = 1000.0 * c.translation;
      f["translation_sigma_mm"] = 1000.0 * c.translation_sigma;
      f["rotation_deg"] = RadToDeg(c.rotation);
      f["rotation_sigma_deg"] = RadToDeg(c.rotation_sigma);
    }
    j["facilities"].push_back(f);
  }
  j["possibly_bumped_landmarks"] = nlohmann::json::array();
  for (const auto& l : r.possibly_bumped_landmarks)
    j["possibly_bumped_landmarks"].push_back({{"id", l.id},
                                              {"tag_id", l.tag_id},
                                              {"normalized_residual_before", l.normalized_residual_before},
                                              {"normalized_residual_after", l.normalized_residual_after},
                                              {"rejected_before", l.rejected_before},
                                              {"rejected_after", l.rejected_after},
                                              {"reason", l.reason}});
  return j.dump(2) + "\n";
}

std::string ChangeReportTable(const ChangeReport& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "changes from capture %lld (%s) to capture %lld (%s): %d facilities changed\n",
                r.before_capture, r.before_time.c_str(), r.after_capture, r.after_time.c_str(), r.ChangedCount());
  out += line;
  std::snprintf(line, sizeof line, "%-14s %-14s %10s %10s %10s %10s\n", "facility", "change", "move mm", "3σ mm",
                "turn deg", "3σ deg");
  out += line;
  std::vector<const FacilityChange*> rows;
  for (const auto& c : r.facilities) rows.push_back(&c);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const FacilityChange* a, const FacilityChange* b) { return a->Changed() && !b->Changed(); });
  for (const FacilityChange* c : rows) {
    if (c->has_before && c->has_after) {
      std::snprintf(line, sizeof line, "%-14s %-14s %10.1f %10.1f %10.2f %10.2f\n", c->id.c_str(), ToString(c->kind),
                    1000.0 * c->translation, 1000.0 * r.options.sigma_factor * c->translation_sigma,
                    RadToDeg(c->rotation), RadToDeg(r.options.sigma_factor * c->rotation_sigma));
    } else {
      std::snprintf(line, sizeof line, "%-14s %-14s %10s %10s %10s %10s\n", c->id.c_str(), ToString(c->kind), "-", "-",
                    "-", "-");
    }
    out += line;
  }
  for (const auto& l : r.possibly_bumped_landmarks) {
    std::snprintf(line, sizeof line, "landmark %s (tag %d) possibly bumped: %s\n", l.id.c_str(), l.tag_id,
                  l.reason.c_str());
    out += line;
  }
  return out;
}

}  // namespace plantshadow
