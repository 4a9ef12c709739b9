#include "plantshadow/survey/report.h"

#include <cmath>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "plantshadow/core/units.h"
#include "plantshadow/plant/hall_truth.h"

namespace plantshadow {

using nlohmann::json;

std::optional<Accuracy> CompareWithTruth(const Shadow& shadow, const std::optional<SimulationSpec>& truth) {
  if (!truth) return std::nullopt;
  Accuracy acc;
  double sum_xy2 = 0.0;
  double sum_yaw2 = 0.0;
  double sum_sigma = 0.0;
  double sum_z_xy2 = 0.0, sum_z_yaw2 = 0.0;
  int n_z_xy = 0, n_z_yaw = 0;
  for (const FacilityResult& f : shadow.facilities) {
    if (!f.found) continue;
    auto it = truth->plant_from_facility.find(f.id);
    if (it == truth->plant_from_facility.end()) continue;
    FacilityError e;
    e.id = f.id;
    e.xy_error = (f.plant_from_facility.position.head<2>() - it->second.position.head<2>()).norm();
    e.yaw_error = WrapAngle(f.plant_from_facility.yaw - it->second.yaw);
    acc.max_xy_error = std::max(acc.max_xy_error, e.xy_error);
    acc.max_abs_yaw_error = std::max(acc.max_abs_yaw_error, std::abs(e.yaw_error));
    sum_xy2 += e.xy_error * e.xy_error;
    sum_yaw2 += e.yaw_error * e.yaw_error;
    const double sigma_xy = f.SigmaXy();
    sum_sigma += sigma_xy;
    if (sigma_xy > 0.0) {
      const double z = e.xy_error / sigma_xy;
      sum_z_xy2 += z * z;
      ++n_z_xy;
      if (z > 2.0) ++acc.beyond_2_sigma_xy;
    }
    if (const double sigma_yaw = f.SigmaYaw(); sigma_yaw > 0.0) {
      const double z = e.yaw_error / sigma_yaw;
      sum_z_yaw2 += z * z;
      ++n_z_yaw;
    }
    acc.facilities.push_back(e);
  }
  if (acc.facilities.empty()) return std::nullopt;
  const double n = static_cast<double>(acc.facilities.size());
  acc.rms_xy_error = std::sqrt(sum_xy2 / n);
  acc.rms_yaw_error = std::sqrt(sum_yaw2 / n);
  acc.mean_predicted_sigma_xy = sum_sigma / n;
  if (n_z_xy > 0) acc.mean_normalised_xy_error2 = sum_z_xy2 / n_z_xy;
  if (n_z_yaw > 0) acc.mean_normalised_yaw_error2 = sum_z_yaw2 / n_z_yaw;
  return acc;
}

namespace {

json CameraJson(const Plant& plant, const Observations& obs, const Shadow& shadow) {
  const Eigen::Matrix3d r = shadow.plant_from_camera.RotationMatrix();
  const Eigen::Vector3d rpy = r.eulerAngles(2, 1, 0);  // yaw, pitch, roll (Rz Ry Rx)
  json camera;
  camera["description"] = shadow.camera;
  camera["position_m"] = {shadow.plant_from_camera.translation.x(), shadow.plant_from_camera.translation.y(),
                          shadow.plant_from_camera.translation.z()};
  camera["rotation_zyx_deg"] = {RadToDeg(rpy(0)), RadToDeg(rpy(1)), RadToDeg(rpy(2))};
  camera["sigma_position_mm"] = {std::sqrt(shadow.camera_covariance(3, 3)) * 1e3,
                                 std::sqrt(shadow.camera_covariance(4, 4)) * 1e3,
                                 std::sqrt(shadow.camera_covariance(5, 5)) * 1e3};
  camera["sigma_rotation_deg"] = {RadToDeg(std::sqrt(shadow.camera_covariance(0, 0))),
                                  RadToDeg(std::sqrt(shadow.camera_covariance(1, 1))),
                                  RadToDeg(std::sqrt(shadow.camera_covariance(2, 2)))};
  json landmarks = json::array();
  json rejected = json::array();
  for (const auto& l : shadow.landmarks) {
    landmarks.push_back(LandmarkResultToJson(l));
    if (l.rejected) rejected.push_back(l.id);
  }
  camera["landmarks"] = landmarks;
  camera["rejected_landmarks"] = rejected;
  if (obs.clock == "virtual" && plant.simulation) {
    const Rigid3d& truth = plant.simulation->plant_from_camera;
    camera["error_position_mm"] = (shadow.plant_from_camera.translation - truth.translation).norm() * 1e3;
    camera["error_rotation_deg"] = RadToDeg(shadow.plant_from_camera.rotation.angularDistance(truth.rotation));
  }
  return camera;
}

// The measured base height beside the plan's (and the truth's, in a simulation).
json HeightJson(const FacilityResult& f, const std::optional<HallTruth>& truth) {
  if (!f.height) return nullptr;
  const FacilityHeight& h = *f.height;
  json j{{"planned_base_mm", h.planned_base * 1e3},
         {"planned_sigma_mm", h.planned_sigma * 1e3},
         {"measured_base_mm", h.measured_base * 1e3},
         {"sigma_mm", h.sigma * 1e3},
         {"off_plan", h.off_plan}};
  if (truth)
    if (auto pose = truth->PlantFromFacility(f.id)) j["true_base_mm"] = pose->position.z() * 1e3;
  return j;
}

json FacilitiesJson(const Plant& plant, const Shadow& shadow, const std::optional<Accuracy>& acc) {
  std::optional<HallTruth> truth;
  if (acc && plant.simulation) truth.emplace(plant);
  json facilities = json::array();
  for (const auto& f : shadow.facilities) {
    json jf{{"id", f.id}, {"name", f.name}, {"tag_id", f.tag_id}, {"found", f.found}};
    if (f.found) {
      jf["x_m"] = f.plant_from_facility.position.x();
      jf["y_m"] = f.plant_from_facility.position.y();
      jf["z_m"] = f.plant_from_facility.position.z();
      jf["yaw_deg"] = RadToDeg(f.plant_from_facility.yaw);
      jf["sigma_x_mm"] = f.SigmaX() * 1e3;
      jf["sigma_y_mm"] = f.SigmaY() * 1e3;
      jf["sigma_xy_mm"] = f.SigmaXy() * 1e3;
      jf["sigma_yaw_deg"] = RadToDeg(f.SigmaYaw());
      jf["observations"] = f.observations;
      jf["height"] = HeightJson(f, truth);
      if (acc) {
        for (const auto& e : acc->facilities) {
          if (e.id != f.id) continue;
          jf["error_xy_mm"] = e.xy_error * 1e3;
          jf["error_yaw_deg"] = RadToDeg(e.yaw_error);
        }
      }
    }
    facilities.push_back(jf);
  }
  return facilities;
}

json AccuracyJson(const Accuracy& acc) {
  return {{"max_xy_error_mm", acc.max_xy_error * 1e3},
          {"rms_xy_error_mm", acc.rms_xy_error * 1e3},
          {"max_abs_yaw_error_deg", RadToDeg(acc.max_abs_yaw_error)},
          {"rms_yaw_error_deg", RadToDeg(acc.rms_yaw_error)},
          {"mean_predicted_sigma_xy_mm", acc.mean_predicted_sigma_xy * 1e3},
          {"mean_normalised_xy_error_squared", acc.mean_normalised_xy_error2},
          {"mean_normalised_yaw_error_squared", acc.mean_normalised_yaw_error2},
          {"facilities_beyond_2_sigma_xy", acc.beyond_2_sigma_xy},
          {"facilities_compared", acc.facilities.size()}};
}

}  // namespace

std::string ReportJson(const Plant& plant, const Observations& obs, const Shadow& shadow,
                       const std::vector<std::string>& messages) {
  json j;
  j["format"] = "plantshadow-report";
  j["version"] = 1;
  j["plant"] = plant.name;
  j["captured_at"] = shadow.captured_at;
  j["method"] = shadow.method;
  j["strategy"] = shadow.strategy;
  j["seed"] = obs.seed;
  j["camera"] = CameraJson(plant, obs, shadow);
  const std::optional<Accuracy> acc =
      obs.clock == "virtual" ? CompareWithTruth(shadow, plant.simulation) : std::nullopt;
  j["facilities"] = FacilitiesJson(plant, shadow, acc);
  json off_plan = json::array();
  for (const auto& f : shadow.facilities)
    if (f.height && f.height->off_plan) off_plan.push_back(f.id);
  j["heights_off_plan"] = off_plan;
  if (acc) j["accuracy"] = AccuracyJson(*acc);

  // Found: the plant's tags with a fine observation (a tag the plant does not
  // list is "unknown", never counted as found).
  std::set<int> fine_tags;
  for (int id : obs.FineTagIds())
    if (plant.FindLandmarkByTag(id) || plant.FindFacilityByTag(id)) fine_tags.insert(id);
  const int markers = static_cast<int>(plant.landmarks.size() + plant.facilities.size());
  j["timing"] = {{"rough_scan_s", obs.rough_scan_seconds},
                 {"fine_scan_s", obs.fine_scan_seconds},
                 {"fine_scan_per_marker_s", obs.FineSecondsPerMarker()},
                 {"total_s", obs.TotalSeconds()},
                 {"clock", obs.clock}};
  j["markers"] = {{"expected", markers},
                  {"found", fine_tags.size()},
                  {"missing", obs.missing_tags},
                  {"hidden", obs.hidden_tags},
                  {"unknown", obs.unknown_tags}};
  j["messages"] = messages;
  return j.dump(2) + "\n";
}

}  // namespace plantshadow
