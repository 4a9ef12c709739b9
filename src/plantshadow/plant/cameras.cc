#include "plantshadow/plant/cameras.h"

#include <cstdint>
#include <set>

#include "plantshadow/core/decimal.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/cameras_yaml.h"
#include "plantshadow/plant/plant_file.h"

namespace plantshadow {

bool HasCameraList(const Plant& plant) { return !plant.cameras.empty(); }

std::vector<std::string> CameraIds(const Plant& plant) {
  if (plant.cameras.empty()) return {plant.camera.id};
  std::vector<std::string> ids;
  for (const auto& c : plant.cameras) ids.push_back(c.id);
  return ids;
}

const CameraSpec* FindCamera(const Plant& plant, const std::string& camera_id) {
  if (plant.cameras.empty()) return camera_id == plant.camera.id ? &plant.camera : nullptr;
  for (const auto& c : plant.cameras)
    if (c.id == camera_id) return &c;
  return nullptr;
}

Result<Plant> PlantForCamera(const Plant& plant, const std::string& camera_id) {
  if (plant.cameras.empty()) {
    if (camera_id == plant.camera.id) return plant;
    return MakeError(ErrorCode::kInvalidArgument, plant.source_path + ": the plant has one camera (`camera:`), no camera " +
                                                      yaml_schema::Quoted(camera_id));
  }
  for (size_t i = 0; i < plant.cameras.size(); ++i) {
    if (plant.cameras[i].id != camera_id) continue;
    Plant one = plant;
    one.camera = plant.cameras[i];
    one.cameras.clear();
    if (one.simulation) {
      SimulationSpec& sim = *one.simulation;
      sim.plant_from_camera = plant.simulation->plant_from_camera_by_id.at(camera_id);
      sim.plant_from_camera_by_id.clear();
      sim.seed = static_cast<unsigned>((static_cast<uint64_t>(sim.seed) + 7919ULL * (i + 1)) & 0xffffffffULL);
    }
    return one;
  }
  std::string known;
  for (const auto& c : plant.cameras) known += (known.empty() ? "" : ", ") + c.id;
  return MakeError(ErrorCode::kInvalidArgument, plant.source_path + ": no camera " + yaml_schema::Quoted(camera_id) +
                                                    " in the plant's cameras list (" + known + ")");
}

bool IsValidCameraId(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
                    c == '.';
    if (!ok) return false;
  }
  return id != "." && id != "..";
}

namespace camera_yaml {
namespace {

using namespace yaml_schema;  // NOLINT(google-build-using-namespace): the schema walk

Eigen::Vector3d CameraXyz(MapReader& m) {
  return Eigen::Vector3d(m.RequiredNumber("x", " in metres"), m.RequiredNumber("y", " in metres"),
                         m.RequiredNumber("z", " in metres"));
}

// {uri, profile, approximate_position} of one camera into `spec` (the id is read by the caller).
void ReadCameraFields(const Parser& p, MapReader& m, CameraSpec& spec, bool position_required) {
  spec.uri = m.Text("uri", std::string("sim:"), true);
  CheckCameraUri(m, spec.uri);
  spec.profile = m.Text("profile", std::string(), false);
  if (position_required)
    m.Require("approximate_position", "the camera's approximate mounting {x, y, z} in metres (it aims the first scan "
                                      "and assigns the marks to the cameras)");
  if (m.Has("approximate_position")) {
    MapReader a(p, m.Value("approximate_position"), m.KeyMark("approximate_position"), m.Sub("approximate_position"));
    spec.approximate_position = CameraXyz(a);
    a.Finish();
  }
  m.Finish();
}

Rigid3d ReadCameraPose(const Parser& p, const YAML::Node& node, const YAML::Mark& mark, const std::string& path) {
  MapReader c(p, node, mark, path);
  const Eigen::Vector3d t = CameraXyz(c);
  const double roll = c.AngleDeg("roll_deg", std::nullopt);
  const double pitch = c.AngleDeg("pitch_deg", std::nullopt);
  const double yaw = c.AngleDeg("yaw_deg", std::nullopt);
  c.Finish();
  return Rigid3d(RotationFromRollPitchYaw(roll, pitch, yaw), t);
}

void ReadCameraList(const Parser& p, MapReader& root, Plant& plant) {
  const YAML::Node list = root.Value("cameras");
  if (!list.IsSequence() || list.size() == 0)
    root.Fail("cameras", "expected a non-empty list of cameras (- id: ..., uri: ..., approximate_position: ...), got " +
                             (list.IsSequence() ? std::string("an empty list") : Describe(list)));
  std::set<std::string> ids;
  std::set<std::string> network_uris;
  ForEachInList(root, "cameras", [&](const YAML::Node& node, const YAML::Mark& mark, const std::string& path) {
    MapReader m(p, node, mark, path);
    CameraSpec spec;
    spec.id = m.Text("id", std::nullopt, true);
    if (!IsValidCameraId(spec.id))
      m.Fail("id", "expected a camera id of 1 to 64 letters, digits, '_', '-' or '.', got " + Quoted(spec.id));
    if (!ids.insert(spec.id).second) m.Fail("id", "duplicate camera id " + Quoted(spec.id));
    ReadCameraFields(p, m, spec, true);
    if (spec.uri.rfind("sim:", 0) != 0 && !network_uris.insert(spec.uri).second)
      p.Fail(mark, path + ".uri", "the URI " + Quoted(spec.uri) + " is already another camera's (one entry per camera)");
    plant.cameras.push_back(spec);
  });
  plant.camera = plant.cameras.front();
}

}  // namespace

void CheckCameraUri(MapReader& m, const std::string& uri) {
  if (uri == "sim:" || uri.rfind("sim:", 0) == 0) return;
  for (const std::string scheme : {"vapix://", "onvif://"}) {
    if (uri.rfind(scheme, 0) != 0) continue;
    std::string rest = uri.substr(scheme.size());
    std::string authority = rest.substr(0, rest.find('/'));
    size_t at = authority.rfind('@');
    std::string user = at == std::string::npos ? "" : authority.substr(0, at);
    std::string host = at == std::string::npos ? authority : authority.substr(at + 1);
    if (user.find(':') != std::string::npos)
      m.Fail("uri", "a password does not belong in the plant file; write " + scheme + "user@host and give the password to the camera driver separately");
    if (host.empty() || host[0] == ':') m.Fail("uri", "expected " + scheme + "user@host[:port], got no host in " + Quoted(uri));
    return;
  }
  m.Fail("uri", "expected \"sim:\", \"vapix://user@host[:port]\" or \"onvif://user@host[:port][/path]\", got " + Quoted(uri));
}

void ReadCameraSections(const Parser& p, MapReader& root, Plant& plant) {
  const bool one = root.Has("camera");
  const bool list = root.Has("cameras");
  if (one && list)
    root.Fail("cameras", "expected either camera: (one camera) or cameras: (a list of cameras), got both");
  if (one) {
    MapReader m(p, root.Value("camera"), root.KeyMark("camera"), "camera");
    ReadCameraFields(p, m, plant.camera, false);
  }
  if (list) ReadCameraList(p, root, plant);
}

void ReadTrueCameraPoses(const Parser& p, MapReader& sim_map, const Plant& plant, SimulationSpec& sim) {
  if (plant.cameras.empty()) {
    if (sim_map.Has("cameras"))
      sim_map.Fail("cameras", "expected simulation.camera (the plant has one camera, `camera:`), got a cameras map");
    sim_map.Require("camera", "the true camera pose {x, y, z, roll_deg, pitch_deg, yaw_deg}");
    sim.plant_from_camera = ReadCameraPose(p, sim_map.Value("camera"), sim_map.KeyMark("camera"), sim_map.Sub("camera"));
    return;
  }
  if (sim_map.Has("camera"))
    sim_map.Fail("camera", "expected simulation.cameras (the true pose of every camera of the cameras list, by id), got "
                           "simulation.camera");
  sim_map.Require("cameras", "the true pose {x, y, z, roll_deg, pitch_deg, yaw_deg} of every camera, by id");
  ForEachInIdMap(sim_map, "cameras", [&](const std::string& id, const YAML::Node& node, const YAML::Mark& mark,
                                         const std::string& path) {
    if (!FindCamera(plant, id)) p.Fail(mark, path, "no camera has the id " + Quoted(id));
    sim.plant_from_camera_by_id[id] = ReadCameraPose(p, node, mark, path);
  });
  for (size_t i = 0; i < plant.cameras.size(); ++i)
    if (!sim.plant_from_camera_by_id.count(plant.cameras[i].id))
      p.Fail(sim_map.KeyMark("cameras"), sim_map.Sub("cameras"),
             "missing the true pose of camera " + Quoted(plant.cameras[i].id) + " (cameras[" + std::to_string(i) +
                 "]); a simulated plant needs one for every camera");
  sim.plant_from_camera = sim.plant_from_camera_by_id.at(plant.cameras.front().id);
}

namespace {

void EmitCameraXyz(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Key << "x" << YAML::Value << ShortestDecimal(v.x()) << YAML::Key << "y" << YAML::Value
      << ShortestDecimal(v.y()) << YAML::Key << "z" << YAML::Value << ShortestDecimal(v.z());
}

void EmitCameraFields(YAML::Emitter& out, const CameraSpec& c) {
  out << YAML::Key << "uri" << YAML::Value << c.uri << YAML::Key << "profile" << YAML::Value << c.profile;
  if (c.approximate_position) {
    out << YAML::Key << "approximate_position" << YAML::Value << YAML::Flow << YAML::BeginMap;
    EmitCameraXyz(out, *c.approximate_position);
    out << YAML::EndMap;
  }
}

void EmitCameraPose(YAML::Emitter& out, const Rigid3d& pose) {
  out << YAML::Flow << YAML::BeginMap;
  EmitCameraXyz(out, pose.translation);
  const Eigen::Vector3d rpy = RollPitchYawFromRotation(pose.RotationMatrix());
  out << YAML::Key << "roll_deg" << YAML::Value << ShortestDecimal(RadToDeg(rpy[0]));
  out << YAML::Key << "pitch_deg" << YAML::Value << ShortestDecimal(RadToDeg(rpy[1]));
  out << YAML::Key << "yaw_deg" << YAML::Value << ShortestDecimal(RadToDeg(rpy[2]));
  out << YAML::EndMap;
}

}  // namespace

void EmitCameraSections(YAML::Emitter& out, const Plant& plant) {
  if (plant.cameras.empty()) {
    out << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
    EmitCameraFields(out, plant.camera);
    out << YAML::EndMap;
    return;
  }
  out << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : plant.cameras) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << c.id;
    EmitCameraFields(out, c);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void EmitTrueCameraPoses(YAML::Emitter& out, const Plant& plant, const SimulationSpec& sim) {
  if (plant.cameras.empty()) {
    out << YAML::Key << "camera" << YAML::Value;
    EmitCameraPose(out, sim.plant_from_camera);
    return;
  }
  out << YAML::Key << "cameras" << YAML::Value << YAML::BeginMap;
  for (const auto& c : plant.cameras) {
    auto it = sim.plant_from_camera_by_id.find(c.id);
    if (it == sim.plant_from_camera_by_id.end()) continue;
    out << YAML::Key << c.id << YAML::Value;
    EmitCameraPose(out, it->second);
  }
  out << YAML::EndMap;
}

}  // namespace camera_yaml
}  // namespace plantshadow
