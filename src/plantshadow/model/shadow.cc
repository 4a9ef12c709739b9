#include "plantshadow/model/shadow.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "plantshadow/core/json_reader.h"
#include "plantshadow/core/units.h"
#include "plantshadow/model/record.h"

namespace plantshadow {
namespace {

using nlohmann::json;

json PoseToJson(const PlanarPose& p) {
  return {{"x", p.position.x()}, {"y", p.position.y()}, {"z", p.position.z()}, {"yaw_deg", RadToDeg(p.yaw)}};
}

PlanarPose ReadPose(JsonReader& r, const json& obj, const std::string& path, const char* key) {
  PlanarPose p;
  const json* v = r.Field(obj, path, key);
  if (!v) return p;
  const std::string sub = path + "." + key;
  p.position = {r.Number(*v, sub, "x"), r.Number(*v, sub, "y"), r.Number(*v, sub, "z")};
  p.yaw = DegToRad(r.Number(*v, sub, "yaw_deg"));
  return p;
}

// "height": null, or the measured base height in millimetres.
json HeightToJson(const FacilityHeight& h) {
  return {{"planned_base_mm", h.planned_base * 1e3},
          {"planned_sigma_mm", h.planned_sigma * 1e3},
          {"measured_base_mm", h.measured_base * 1e3},
          {"sigma_mm", h.sigma * 1e3},
          {"off_plan", h.off_plan}};
}

// Optional for layouts written before heights were measured.
std::optional<FacilityHeight> ReadHeight(JsonReader& r, const json& jf, const std::string& path) {
  const auto it = jf.find("height");
  if (it == jf.end() || it->is_null()) return std::nullopt;
  const std::string sub = path + ".height";
  if (!it->is_object()) {
    r.Fail(sub, "expected null or an object");
    return std::nullopt;
  }
  r.OnlyKeys(*it, sub, {"planned_base_mm", "planned_sigma_mm", "measured_base_mm", "sigma_mm", "off_plan"});
  FacilityHeight h;
  h.planned_base = r.NumberIn(*it, sub, "planned_base_mm", -1e5, 1e5, "mm") * 1e-3;
  h.planned_sigma = r.NumberIn(*it, sub, "planned_sigma_mm", 0.0, 1e5, "mm") * 1e-3;
  h.measured_base = r.NumberIn(*it, sub, "measured_base_mm", -1e5, 1e5, "mm") * 1e-3;
  h.sigma = r.NumberIn(*it, sub, "sigma_mm", 0.0, 1e5, "mm") * 1e-3;
  h.off_plan = r.Bool(*it, sub, "off_plan");
  return h;
}

}  // namespace

double FacilityResult::SigmaX() const { return std::sqrt(covariance(0, 0)); }
double FacilityResult::SigmaY() const { return std::sqrt(covariance(1, 1)); }
double FacilityResult::SigmaYaw() const { return std::sqrt(covariance(2, 2)); }
double FacilityResult::SigmaXy() const { return std::sqrt(covariance(0, 0) + covariance(1, 1)); }

const FacilityResult* Shadow::FindFacility(const std::string& id) const {
  for (const auto& f : facilities)
    if (f.id == id) return &f;
  return nullptr;
}

json LandmarkResultToJson(const LandmarkResult& l) {
  return {{"id", l.id},
          {"tag_id", l.tag_id},
          {"found", l.found},
          {"rejected", l.rejected},
          {"residual_deg", RadToDeg(l.residual)},
          {"normalized_residual", l.normalized_residual},
          {"message", l.message}};
}

std::string ShadowToJson(const Shadow& s) {
  json j = RecordHeader(kLayoutRecord);
  j["plant"] = s.plant_name;
  j["hall"] = s.hall_name;
  j["captured_at"] = s.captured_at;
  j["camera"] = s.camera;
  j["method"] = s.method;
  j["strategy"] = s.strategy;
  j["camera_seconds"] = s.camera_seconds;
  const Eigen::Quaterniond q = s.plant_from_camera.rotation;
  j["plant_from_camera"] = {{"translation", {s.plant_from_camera.translation.x(), s.plant_from_camera.translation.y(),
                                             s.plant_from_camera.translation.z()}},
                            {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                            {"covariance", MatrixToJson(s.camera_covariance)}};
  json facilities = json::array();
  for (const auto& f : s.facilities) {
    json jf{{"id", f.id},
            {"name", f.name},
            {"kind", f.kind},
            {"tag_id", f.tag_id},
            {"found", f.found},
            {"observations", f.observations},
            {"pose", PoseToJson(f.plant_from_facility)},
            {"marker_pose", PoseToJson(f.plant_from_marker)},
            {"sigma",
             {{"x_mm", f.SigmaX() * 1e3},
              {"y_mm", f.SigmaY() * 1e3},
              {"xy_mm", f.SigmaXy() * 1e3},
              {"yaw_deg", RadToDeg(f.SigmaYaw())}}},
            {"covariance_x_y_yaw", MatrixToJson(f.covariance)}};
    if (!f.cameras.empty()) jf["cameras"] = f.cameras;
    jf["height"] = f.height ? HeightToJson(*f.height) : json(nullptr);
    facilities.push_back(jf);
  }
  j["facilities"] = facilities;
  json landmarks = json::array();
  for (const auto& l : s.landmarks) landmarks.push_back(LandmarkResultToJson(l));
  j["landmarks"] = landmarks;
  if (!s.cameras.empty()) {
    json cameras = json::array();
    for (const auto& c : s.cameras) {
      const Eigen::Quaterniond cq = c.plant_from_camera.rotation;
      cameras.push_back({{"id", c.id},
                         {"camera", c.camera},
                         {"translation", {c.plant_from_camera.translation.x(), c.plant_from_camera.translation.y(),
                                          c.plant_from_camera.translation.z()}},
                         {"quaternion_wxyz", {cq.w(), cq.x(), cq.y(), cq.z()}},
                         {"covariance", MatrixToJson(c.covariance)}});
    }
    j["cameras"] = cameras;
  }
  return j.dump(2) + "\n";
}

namespace {

// A camera pose: `translation` and a unit `quaternion_wxyz` (identity after an error).
Rigid3d ReadCameraPose(JsonReader& r, const json& j, const std::string& path) {
  const auto t = r.Vector<3>(j, path, "translation");
  const auto q = r.Vector<4>(j, path, "quaternion_wxyz");
  if (!r.error() && std::abs(q.norm() - 1.0) > 1e-6) r.Fail(path + ".quaternion_wxyz", "expected a unit quaternion");
  if (r.error()) return Rigid3d();
  return Rigid3d(Eigen::Quaterniond(q(0), q(1), q(2), q(3)), t);
}

FacilityResult ReadFacilityResult(JsonReader& r, const json& jf, const std::string& path) {
  FacilityResult f;
  f.id = r.String(jf, path, "id");
  f.name = r.String(jf, path, "name");
  f.kind = r.String(jf, path, "kind");
  f.tag_id = r.Int(jf, path, "tag_id");
  f.found = r.Bool(jf, path, "found");
  f.observations = r.Int(jf, path, "observations");
  f.plant_from_facility = ReadPose(r, jf, path, "pose");
  f.plant_from_marker = ReadPose(r, jf, path, "marker_pose");
  f.covariance = r.Matrix<3, 3>(jf, path, "covariance_x_y_yaw");
  if (jf.contains("cameras")) {  // joint solves only
    if (const json* cs = r.Array(jf, path, "cameras")) {
      for (size_t k = 0; k < cs->size() && !r.error(); ++k) {
        if (!(*cs)[k].is_string()) r.Fail(path + ".cameras[" + std::to_string(k) + "]", "expected a camera id");
        else f.cameras.push_back((*cs)[k].get<std::string>());
      }
    }
  }
  f.height = ReadHeight(r, jf, path);
  return f;
}

LandmarkResult ReadLandmarkResult(JsonReader& r, const json& jl, const std::string& path) {
  LandmarkResult l;
  l.id = r.String(jl, path, "id");
  l.tag_id = r.Int(jl, path, "tag_id");
  l.found = r.Bool(jl, path, "found");
  l.rejected = r.Bool(jl, path, "rejected");
  l.residual = DegToRad(r.Number(jl, path, "residual_deg"));
  l.normalized_residual = r.Number(jl, path, "normalized_residual");
  l.message = r.String(jl, path, "message");
  return l;
}

}  // namespace

Result<Shadow> ShadowFromJson(const std::string& text, const std::string& source) {
  auto parsed = ParseRecord(text, kLayoutRecord, source);
  if (!parsed.ok()) return parsed.error();
  const json& j = *parsed;
  JsonReader r(source);
  Shadow s;
  s.plant_name = r.String(j, "$", "plant");
  s.hall_name = r.String(j, "$", "hall");
  s.captured_at = r.String(j, "$", "captured_at");
  s.camera = r.String(j, "$", "camera");
  s.method = r.String(j, "$", "method");
  s.strategy = r.String(j, "$", "strategy");
  s.camera_seconds = r.Number(j, "$", "camera_seconds");
  if (const json* cam = r.Field(j, "$", "plant_from_camera")) {
    s.plant_from_camera = ReadCameraPose(r, *cam, "$.plant_from_camera");
    s.camera_covariance = r.Matrix<6, 6>(*cam, "$.plant_from_camera", "covariance");
  }
  if (const json* fs = r.Array(j, "$", "facilities")) {
    for (size_t i = 0; i < fs->size(); ++i)
      s.facilities.push_back(ReadFacilityResult(r, (*fs)[i], "$.facilities[" + std::to_string(i) + "]"));
  }
  if (const json* ls = r.Array(j, "$", "landmarks")) {
    for (size_t i = 0; i < ls->size(); ++i)
      s.landmarks.push_back(ReadLandmarkResult(r, (*ls)[i], "$.landmarks[" + std::to_string(i) + "]"));
  }
  if (j.contains("cameras")) {  // joint solves only
    if (const json* cs = r.Array(j, "$", "cameras")) {
      for (size_t i = 0; i < cs->size(); ++i) {
        const json& jc = (*cs)[i];
        const std::string path = "$.cameras[" + std::to_string(i) + "]";
        ShadowCamera c;
        c.id = r.String(jc, path, "id");
        c.camera = r.String(jc, path, "camera");
        c.plant_from_camera = ReadCameraPose(r, jc, path);
        if (r.error()) break;
        c.covariance = r.Matrix<6, 6>(jc, path, "covariance");
        s.cameras.push_back(c);
      }
    }
  }
  if (r.error()) return *r.error();
  return s;
}

}  // namespace plantshadow
