#include "plantshadow/survey/shadow.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

using nlohmann::json;

json PoseToJson(const PlanarPose& p) {
  return {{"x", p.position.x()}, {"y", p.position.y()}, {"z", p.position.z()}, {"yaw_deg", RadToDeg(p.yaw)}};
}

// Reads typed fields out of a JSON object and remembers the first error with its path.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  const json* Field(const json& obj, const std::string& path, const char* key) {
    if (!obj.is_object()) return Fail(path, "expected an object");
    auto it = obj.find(key);
    if (it == obj.end()) return Fail(path + "." + key, "missing field");
    return &*it;
  }
  double Number(const json& obj, const std::string& path, const char* key) {
    const json* v = Field(obj, path, key);
    if (!v) return 0.0;
    if (!v->is_number() || !std::isfinite(v->get<double>())) {
      Fail(path + "." + key, "expected a finite number");
      return 0.0;
    }
    return v->get<double>();
  }
  std::string String(const json& obj, const std::string& path, const char* key) {
    const json* v = Field(obj, path, key);
    if (!v) return {};
    if (!v->is_string()) {
      Fail(path + "." + key, "expected a string");
      return {};
    }
    return v->get<std::string>();
  }
  bool Bool(const json& obj, const std::string& path, const char* key) {
    const json* v = Field(obj, path, key);
    if (!v) return false;
    if (!v->is_boolean()) {
      Fail(path + "." + key, "expected true or false");
      return false;
    }
    return v->get<bool>();
  }
  int Int(const json& obj, const std::string& path, const char* key) {
    const json* v = Field(obj, path, key);
    if (!v) return 0;
    if (!v->is_number_integer()) {
      Fail(path + "." + key, "expected an integer");
      return 0;
    }
    return v->get<int>();
  }
  PlanarPose Pose(const json& obj, const std::string& path, const char* key) {
    PlanarPose p;
    const json* v = Field(obj, path, key);
    if (!v) return p;
    const std::string sub = path + "." + key;
    p.position = {Number(*v, sub, "x"), Number(*v, sub, "y"), Number(*v, sub, "z")};
    p.yaw = DegToRad(Number(*v, sub, "yaw_deg"));
    return p;
  }
  template <int R, int C>
  Eigen::Matrix<double, R, C> Matrix(const json& obj, const std::string& path, const char* key) {
    Eigen::Matrix<double, R, C> m = Eigen::Matrix<double, R, C>::Zero();
    const json* v = Field(obj, path, key);
    if (!v) return m;
    if (!v->is_array() || v->size() != static_cast<size_t>(R)) {
      Fail(path + "." + key, "expected " + std::to_string(R) + " rows");
      return m;
    }
    for (int r = 0; r < R; ++r) {
      const json& row = (*v)[static_cast<size_t>(r)];
      if (!row.is_array() || row.size() != static_cast<size_t>(C)) {
        Fail(path + "." + key + "[" + std::to_string(r) + "]", "expected " + std::to_string(C) + " numbers");
        return m;
      }
      for (int c = 0; c < C; ++c) {
        const json& x = row[static_cast<size_t>(c)];
        if (!x.is_number()) {
          Fail(path + "." + key + "[" + std::to_string(r) + "][" + std::to_string(c) + "]", "expected a number");
          return m;
        }
        m(r, c) = x.get<double>();
      }
    }
    return m;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const json& obj, const std::string& path, const char* key) {
    Eigen::Matrix<double, N, 1> v = Eigen::Matrix<double, N, 1>::Zero();
    const json* a = Field(obj, path, key);
    if (!a) return v;
    if (!a->is_array() || a->size() != static_cast<size_t>(N)) {
      Fail(path + "." + key, "expected a list of " + std::to_string(N) + " numbers");
      return v;
    }
    for (int i = 0; i < N; ++i) {
      const json& x = (*a)[static_cast<size_t>(i)];
      if (!x.is_number()) {
        Fail(path + "." + key + "[" + std::to_string(i) + "]", "expected a number");
        return v;
      }
      v(i) = x.get<double>();
    }
    return v;
  }
  const json* Fail(const std::string& path, const std::string& what) {
    if (!error_) error_ = MakeError(ErrorCode::kParse, source_ + ": " + path + ": " + what);
    return nullptr;
  }
  const std::optional<Error>& error() const { return error_; }

 private:
  std::string source_;
  std::optional<Error> error_;
};

template <int R, int C>
json MatrixToJson(const Eigen::Matrix<double, R, C>& m) {
  json rows = json::array();
  for (int r = 0; r < R; ++r) {
    json row = json::array();
    for (int c = 0; c < C; ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

double FacilityResult::SigmaX() const { return std::sqrt(covariance(0, 0)); }
double FacilityResult::SigmaY() const { return std::sqrt(covariance(1, 1)); }
double FacilityResult::SigmaYaw() const { return std::sqrt(covariance(2, 2)); }

const FacilityResult* Shadow::FindFacility(const std::string& id) const {
  for (const auto& f : facilities)
    if (f.id == id) return &f;
  return nullptr;
}

std::string ShadowToJson(const Shadow& s) {
  json j;
  j["format"] = "plantshadow-layout";
  j["version"] = 1;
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
            {"sigma", {{"x_mm", f.SigmaX() * 1e3}, {"y_mm", f.SigmaY() * 1e3}, {"yaw_deg", RadToDeg(f.SigmaYaw())}}},
            {"covariance_x_y_yaw", MatrixToJson(f.covariance)}};
    facilities.push_back(jf);
  }
  j["facilities"] = facilities;
  json landmarks = json::array();
  for (const auto& l : s.landmarks) {
    landmarks.push_back({{"id", l.id},
                         {"tag_id", l.tag_id},
                         {"found", l.found},
                         {"rejected", l.rejected},
                         {"residual_deg", RadToDeg(l.residual)},
                         {"normalized_residual", l.normalized_residual},
                         {"message", l.message}});
  }
  j["landmarks"] = landmarks;
  return j.dump(2) + "\n";
}

Result<Shadow> ShadowFromJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    return MakeError(ErrorCode::kParse, source + ": not valid JSON: " + e.what());
  }
  Reader r(source);
  Shadow s;
  if (r.String(j, "$", "format") != "plantshadow-layout" && !r.error()) {
    return MakeError(ErrorCode::kParse, source + ": $.format: expected \"plantshadow-layout\"");
  }
  if (r.Int(j, "$", "version") != 1 && !r.error()) {
    return MakeError(ErrorCode::kParse, source + ": $.version: expected 1");
  }
  s.plant_name = r.String(j, "$", "plant");
  s.hall_name = r.String(j, "$", "hall");
  s.captured_at = r.String(j, "$", "captured_at");
  s.camera = r.String(j, "$", "camera");
  s.method = r.String(j, "$", "method");
  s.strategy = r.String(j, "$", "strategy");
  s.camera_seconds = r.Number(j, "$", "camera_seconds");
  if (const json* cam = r.Field(j, "$", "plant_from_camera")) {
    const auto t = r.Vector<3>(*cam, "$.plant_from_camera", "translation");
    const auto q = r.Vector<4>(*cam, "$.plant_from_camera", "quaternion_wxyz");
    if (!r.error() && std::abs(q.norm() - 1.0) > 1e-6) r.Fail("$.plant_from_camera.quaternion_wxyz", "expected a unit quaternion");
    s.plant_from_camera = Rigid3d(Eigen::Quaterniond(q(0), q(1), q(2), q(3)), t);
    s.camera_covariance = r.Matrix<6, 6>(*cam, "$.plant_from_camera", "covariance");
  }
  if (const json* fs = r.Field(j, "$", "facilities")) {
    if (!fs->is_array()) r.Fail("$.facilities", "expected a list");
    for (size_t i = 0; fs->is_array() && i < fs->size(); ++i) {
      const json& jf = (*fs)[i];
      const std::string path = "$.facilities[" + std::to_string(i) + "]";
      FacilityResult f;
      f.id = r.String(jf, path, "id");
      f.name = r.String(jf, path, "name");
      f.kind = r.String(jf, path, "kind");
      f.tag_id = r.Int(jf, path, "tag_id");
      f.found = r.Bool(jf, path, "found");
      f.observations = r.Int(jf, path, "observations");
      f.plant_from_facility = r.Pose(jf, path, "pose");
      f.plant_from_marker = r.Pose(jf, path, "marker_pose");
      f.covariance = r.Matrix<3, 3>(jf, path, "covariance_x_y_yaw");
      s.facilities.push_back(f);
    }
  }
  if (const json* ls = r.Field(j, "$", "landmarks")) {
    if (!ls->is_array()) r.Fail("$.landmarks", "expected a list");
    for (size_t i = 0; ls->is_array() && i < ls->size(); ++i) {
      const json& jl = (*ls)[i];
      const std::string path = "$.landmarks[" + std::to_string(i) + "]";
      LandmarkResult l;
      l.id = r.String(jl, path, "id");
      l.tag_id = r.Int(jl, path, "tag_id");
      l.found = r.Bool(jl, path, "found");
      l.rejected = r.Bool(jl, path, "rejected");
      l.residual = DegToRad(r.Number(jl, path, "residual_deg"));
      l.normalized_residual = r.Number(jl, path, "normalized_residual");
      l.message = r.String(jl, path, "message");
      s.landmarks.push_back(l);
    }
  }
  if (r.error()) return *r.error();
  return s;
}

}  // namespace plantshadow
