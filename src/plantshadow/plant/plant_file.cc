#include "plantshadow/plant/plant_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/decimal.h"
#include "plantshadow/core/yaml_reader.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/cameras_yaml.h"
#include "plantshadow/plant/floor_file.h"

namespace plantshadow {
namespace {

using namespace yaml_schema;  // NOLINT(google-build-using-namespace): the schema walk

Eigen::Vector3d ReadXyz(MapReader& m, bool z_optional) {
  Eigen::Vector3d v;
  v.x() = m.RequiredNumber("x", " in metres");
  v.y() = m.RequiredNumber("y", " in metres");
  v.z() = z_optional ? m.OptionalNumber("z", 0.0, " in metres") : m.RequiredNumber("z", " in metres");
  return v;
}

// {x, y, z (default 0), yaw_deg}
PlanarPose ReadPlanarPose(const Parser& p, const YAML::Node& node, const YAML::Mark& mark, const std::string& path,
                          bool z_optional) {
  MapReader m(p, node, mark, path);
  PlanarPose pose;
  pose.position = ReadXyz(m, z_optional);
  pose.yaw = m.AngleDeg("yaw_deg", std::nullopt);
  m.Finish();
  return pose;
}

struct TagFamily {
  const char* name;
  int codes;
};
// libapriltag 3.3: tf->ncodes of each family (checked against the library's tables).
constexpr TagFamily kFamilies[] = {
    {"tag16h5", 30},           {"tag25h9", 35},           {"tag36h11", 587},
    {"tagCircle21h7", 38},     {"tagCircle49h12", 65535}, {"tagCustom48h12", 42211},
    {"tagStandard41h12", 2115}, {"tagStandard52h13", 48714},
};

void ReadHall(const Parser& p, MapReader& root, Plant& plant) {
  root.Require("hall", "a mapping with length, width, height");
  MapReader m(p, root.Value("hall"), root.KeyMark("hall"), "hall");
  plant.hall_name = m.Text("name", std::string(), false);
  plant.hall.length = m.Length("length", std::nullopt, true, true);
  plant.hall.width = m.Length("width", std::nullopt, true, true);
  plant.hall.height = m.Length("height", std::nullopt, true, true);
  std::set<std::string> ids;
  ForEachInList(m, "columns", [&](const YAML::Node& node, const YAML::Mark& mark, const std::string& path) {
    MapReader c(p, node, mark, path);
    Column col;
    col.id = c.Text("id", std::nullopt, true);
    if (!ids.insert(col.id).second) c.Fail("id", "duplicate column id " + Quoted(col.id));
    col.centre.x() = c.RequiredNumber("x", " in metres");
    col.centre.y() = c.RequiredNumber("y", " in metres");
    if (c.Has("size")) {
      auto s = c.Lengths("size", 2, true);
      col.size = Eigen::Vector2d(s[0], s[1]);
    }
    c.Finish();
    plant.hall.columns.push_back(col);
  });
  m.Finish();
}

void ReadMarkers(const Parser& p, MapReader& root, Plant& plant) {
  root.Require("markers", "a mapping with family, size, edge");
  MapReader m(p, root.Value("markers"), root.KeyMark("markers"), "markers");
  std::vector<std::string> names = PlantFileTagFamilies();
  plant.markers.family = m.Choice("family", std::string("tagStandard52h13"), names);
  plant.markers.size = m.Length("size", std::nullopt, true, true);
  plant.markers.edge = m.Choice("edge", std::nullopt, {"outer", "border"}) == "outer" ? TagSizeEdge::kOuter
                                                                                       : TagSizeEdge::kBorder;
  internal::ReadMarkerPrintScale(m, plant.markers);
  m.Finish();
}

// amr: {width, length, safety_margin}: the footprint every station and route is checked with.
void ReadAmr(const Parser& p, MapReader& root, Plant& plant) {
  if (!root.Has("amr")) return;
  MapReader m(p, root.Value("amr"), root.KeyMark("amr"), "amr");
  plant.amr.width = m.Length("width", std::nullopt, true, true);
  plant.amr.length = m.Length("length", std::nullopt, true, true);
  plant.amr.safety_margin = m.Length("safety_margin", AmrSpec().safety_margin, true, false);
  const double hall_size = std::max(plant.hall.length, plant.hall.width);
  for (const char* key : {"width", "length"}) {
    const double v = std::string(key) == "width" ? plant.amr.width : plant.amr.length;
    if (v > hall_size) {
      m.Fail(key, "expected metres and an AMR smaller than the hall (" + ShortestDecimal(hall_size) + " m), got " +
                      ShortestDecimal(v));
    }
  }
  m.Finish();
  plant.amr_given = true;
}

// Tag ids are unique across landmarks and facilities and inside the family's range.
class TagRegistry {
 public:
  explicit TagRegistry(int codes) : codes_(codes) {}
  int Read(MapReader& m, const std::string& owner) {
    long long id = m.Integer("tag_id", std::nullopt);
    if (id < 0 || id >= codes_)
      m.Fail("tag_id", "expected a tag id from 0 to " + std::to_string(codes_ - 1) + " (the family's codes), got " +
                           std::to_string(id));
    auto [it, inserted] = used_.emplace(static_cast<int>(id), owner);
    if (!inserted) m.Fail("tag_id", "tag id " + std::to_string(id) + " is already used by " + it->second);
    return static_cast<int>(id);
  }

 private:
  int codes_;
  std::map<int, std::string> used_;
};

void ReadLandmarks(const Parser& p, MapReader& root, Plant& plant, TagRegistry& tags) {
  std::set<std::string> ids;
  ForEachInList(root, "landmarks", [&](const YAML::Node& node, const YAML::Mark& mark, const std::string& path) {
    MapReader m(p, node, mark, path);
    Landmark l;
    l.id = m.Text("id", std::nullopt, true);
    if (!ids.insert(l.id).second) m.Fail("id", "duplicate landmark id " + Quoted(l.id));
    l.tag_id = tags.Read(m, "landmark " + Quoted(l.id));
    l.position = ReadXyz(m, false);
    l.survey_sigma = m.Length("survey_sigma", 0.005, true, true);
    const std::string facing = m.Choice("facing", std::nullopt, {"up", "down", "wall", "custom"});
    if (facing == "up") {
      l.plant_from_tag_rotation = RotZ(m.AngleDeg("yaw_deg", 0.0));
    } else if (facing == "down") {
      l.plant_from_tag_rotation = RotZ(m.AngleDeg("yaw_deg", 0.0)) * RotX(kPi);
    } else if (facing == "wall") {
      const double normal_yaw = m.AngleDeg("normal_yaw_deg", std::nullopt);
      const double tilt = m.AngleDeg("tilt_deg", 0.0);
      if (std::abs(tilt) >= kPi / 2) m.Fail("tilt_deg", "expected a tilt between -90 and 90 degrees, got " + MapReader::Num(RadToDeg(tilt)));
      l.plant_from_tag_rotation = WallTagRotation(normal_yaw, tilt);
    } else {
      const double roll = m.AngleDeg("roll_deg", std::nullopt);
      const double pitch = m.AngleDeg("pitch_deg", std::nullopt);
      const double yaw = m.AngleDeg("yaw_deg", std::nullopt);
      l.plant_from_tag_rotation = RotationFromRollPitchYaw(roll, pitch, yaw);
    }
    m.Finish();
    plant.landmarks.push_back(l);
  });
}

Shape ReadShape(const Parser& p, MapReader& m) {
  const bool has_box = m.Has("box");
  const bool has_model = m.Has("model");
  if (has_box == has_model)
    m.parser().Fail(m.mark(), m.path(), has_box ? "expected either box or model, got both" : "missing shape, expected box: {size: [l, w, h]} or model: {file: ...}");
  Shape shape;
  if (has_box) {
    MapReader b(p, m.Value("box"), m.KeyMark("box"), m.Sub("box"));
    shape.kind = Shape::Kind::kBox;
    b.Require("size", "[length, width, height] in metres");
    auto s = b.Lengths("size", 3, true);
    shape.size = Eigen::Vector3d(s[0], s[1], s[2]);
    if (b.Has("origin")) {
      auto o = b.Lengths("origin", 3, false);
      shape.origin = Eigen::Vector3d(o[0], o[1], o[2]);
    }
    b.Finish();
  } else {
    MapReader md(p, m.Value("model"), m.KeyMark("model"), m.Sub("model"));
    shape.kind = Shape::Kind::kModel;
    shape.model_path = md.Text("file", std::nullopt, true);
    if (md.Has("units")) {
      const YAML::Node u = md.Value("units");
      static const std::map<std::string, double> kNamed = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}, {"ft", 0.3048}};
      if (u.IsScalar() && kNamed.count(u.Scalar())) {
        shape.units = kNamed.at(u.Scalar());
      } else {
        std::string expected = "expected m, cm, mm, in, ft or the model's unit in metres";
        if (!u.IsScalar()) md.Fail("units", expected + ", got " + Describe(u));
        shape.units = NumberOf(p, u, md.KeyMark("units"), md.Sub("units"), " (the model's unit in metres) or m, cm, mm, in, ft");
        if (!(shape.units > 0.0)) md.Fail("units", expected + " (> 0), got " + u.Scalar());
      }
    }
    shape.up_axis = md.Choice("up_axis", std::string("z"), {"z", "y"});
    md.Finish();
  }
  return shape;
}

void ReadFacilities(const Parser& p, MapReader& root, Plant& plant, TagRegistry& tags) {
  std::set<std::string> ids;
  std::map<std::string, std::string> station_owner;
  ForEachInList(root, "facilities", [&](const YAML::Node& node, const YAML::Mark& mark, const std::string& path) {
    MapReader m(p, node, mark, path);
    Facility f;
    f.id = m.Text("id", std::nullopt, true);
    if (!ids.insert(f.id).second) m.Fail("id", "duplicate facility id " + Quoted(f.id));
    f.name = m.Text("name", f.id, false);
    f.kind = m.Text("kind", std::nullopt, true);
    f.tag_id = tags.Read(m, "facility " + Quoted(f.id));
    m.Require("marker", "the measure mark's mounting pose {x, y, z, yaw_deg} on the facility");
    f.facility_from_marker = ReadPlanarPose(p, m.Value("marker"), m.KeyMark("marker"), m.Sub("marker"), false);
    f.shape = ReadShape(p, m);
    ForEachInList(m, "stations", [&](const YAML::Node& sn, const YAML::Mark& smark, const std::string& spath) {
      MapReader s(p, sn, smark, spath);
      Station st;
      st.id = s.Text("id", std::nullopt, true);
      auto [it, inserted] = station_owner.emplace(st.id, f.id);
      if (!inserted) s.Fail("id", "duplicate station id " + Quoted(st.id) + " (already on facility " + Quoted(it->second) + "; station ids are unique in the plant)");
      st.kind = s.Choice("kind", std::nullopt, {"source", "target", "both"});
      st.facility_from_station.position = ReadXyz(s, true);
      st.facility_from_station.yaw = s.AngleDeg("yaw_deg", std::nullopt);
      s.Finish();
      f.stations.push_back(st);
    });
    if (m.Has("expected_pose"))
      f.expected_plant_from_facility = ReadPlanarPose(p, m.Value("expected_pose"), m.KeyMark("expected_pose"), m.Sub("expected_pose"), true);
    internal::ReadFacilityHeightAndMounting(p, m, f);
    m.Finish();
    plant.facilities.push_back(f);
  });
}

void ReadMechanics(MapReader& m, MechanicsModel& k) {
  struct Field {
    const char* key;
    double* value;
    double min;  // inclusive
    const char* unit;
  };
  const double lo = -1e300;
  const Field fields[] = {
      {"pan_backlash_deg", &k.pan_backlash_deg, 0.0, " in degrees"},
      {"tilt_backlash_deg", &k.tilt_backlash_deg, 0.0, " in degrees"},
      {"repeatability_at_full_speed_deg", &k.repeatability_at_full_speed_deg, 0.0, " in degrees"},
      {"repeatability_at_min_speed_deg", &k.repeatability_at_min_speed_deg, 0.0, " in degrees"},
      {"tilt_error_slope", &k.tilt_error_slope, lo, " (dimensionless)"},
      {"tilt_error_offset_deg", &k.tilt_error_offset_deg, lo, " in degrees"},
      {"tilt_axis_offset_deg", &k.tilt_axis_offset_deg, lo, " in degrees"},
      {"pan_offset_deg", &k.pan_offset_deg, lo, " in degrees"},
      {"readout_resolution_deg", &k.readout_resolution_deg, 0.0, " in degrees"},
      {"min_speed_deg_s", &k.min_speed_deg_s, 1e-9, " in degrees per second"},
      {"max_speed_deg_s", &k.max_speed_deg_s, 1e-9, " in degrees per second"},
      {"acceleration_deg_s2", &k.acceleration_deg_s2, 1e-9, " in degrees per second squared"},
      {"settle_time_s", &k.settle_time_s, 0.0, " in seconds"},
      {"zoom_travel_time_s", &k.zoom_travel_time_s, 0.0, " in seconds"},
      {"command_latency_s", &k.command_latency_s, 0.0, " in seconds"},
      {"frame_rate_hz", &k.frame_rate_hz, 1e-9, " in hertz"},
      {"stream_latency_s", &k.stream_latency_s, 0.0, " in seconds"},
      {"rest_report_lead_s", &k.rest_report_lead_s, 0.0, " in seconds"},
  };
  for (const auto& f : fields) {
    *f.value = m.OptionalNumber(f.key, *f.value, f.unit);
    if (*f.value < f.min)
      m.Fail(f.key, std::string("expected a number") + (f.min > 0 ? " > 0" : " >= 0") + f.unit + ", got " + MapReader::Num(*f.value));
  }
  if (k.max_speed_deg_s < k.min_speed_deg_s) m.Fail("max_speed_deg_s", "expected max_speed_deg_s >= min_speed_deg_s");
  m.Finish();
}

// The camera responses vision/camera_response.h parses (plant/ may not include vision/).
bool IsResponseName(const std::string& text) {
  if (text == "linear" || text == "srgb") return true;
  std::istringstream in(text);
  std::string word;
  double g = 0.0;
  return in >> word && word == "gamma" && in >> g && (in >> std::ws).eof() && g >= 0.2 && g <= 5.0;
}

void ReadImaging(MapReader& m, ImagingModel& k) {
  auto int_in = [&](const char* key, int& v, long long min, long long max) {
    long long x = m.Integer(key, v);
    if (x < min || x > max) m.Fail(key, "expected an integer from " + std::to_string(min) + " to " + std::to_string(max) + ", got " + std::to_string(x));
    v = static_cast<int>(x);
  };
  int_in("width", k.width, 16, 100000);
  int_in("height", k.height, 16, 100000);
  k.hfov_wide_deg = m.OptionalNumber("hfov_wide_deg", k.hfov_wide_deg, " in degrees");
  k.hfov_tele_deg = m.OptionalNumber("hfov_tele_deg", k.hfov_tele_deg, " in degrees");
  if (!(k.hfov_wide_deg > 0 && k.hfov_wide_deg < 180)) m.Fail("hfov_wide_deg", "expected a field of view between 0 and 180 degrees, got " + MapReader::Num(k.hfov_wide_deg));
  if (!(k.hfov_tele_deg > 0 && k.hfov_tele_deg <= k.hfov_wide_deg)) m.Fail("hfov_tele_deg", "expected a field of view > 0 and <= hfov_wide_deg, got " + MapReader::Num(k.hfov_tele_deg));
  for (auto [key, v] : {std::pair<const char*, double*>{"defocus_blur_px", &k.defocus_blur_px},
                        {"noise_sigma", &k.noise_sigma},
                        {"exposure_variation", &k.exposure_variation}}) {
    *v = m.OptionalNumber(key, *v, "");
    if (*v < 0) m.Fail(key, "expected a number >= 0, got " + MapReader::Num(*v));
  }
  int_in("jpeg_quality", k.jpeg_quality, 1, 100);
  k.response = m.Text("response", k.response, true);
  if (!IsResponseName(k.response)) {
    m.Fail("response", "expected linear, srgb or gamma <g> with g from 0.2 to 5 (e.g. gamma 2.2), got '" + k.response + "'");
  }
  struct Range {
    const char* key;
    double* value;
    double min, max;
    const char* expected;
  };
  for (const Range& r : {Range{"exposure", &k.exposure, 0.05, 20.0, "a gain from 0.05 to 20"},
                         Range{"contrast", &k.contrast, 1e-9, 1.0, "a fraction > 0 and <= 1"},
                         Range{"exposure_time_s", &k.exposure_time_s, 0.0, 1.0, "0 to 1 seconds"},
                         Range{"autofocus_time_s", &k.autofocus_time_s, 0.0, 10.0, "0 to 10 seconds"}}) {
    *r.value = m.OptionalNumber(r.key, *r.value, "");
    if (!(*r.value >= r.min && *r.value <= r.max)) m.Fail(r.key, std::string("expected ") + r.expected + ", got " + MapReader::Num(*r.value));
  }
  m.Finish();
}

void ReadSimulation(const Parser& p, MapReader& root, Plant& plant) {
  if (!root.Has("simulation")) return;
  MapReader m(p, root.Value("simulation"), root.KeyMark("simulation"), "simulation");
  SimulationSpec sim;
  long long seed = m.Integer("seed", 1);
  if (seed < 0 || seed > 4294967295LL) m.Fail("seed", "expected an integer from 0 to 4294967295, got " + std::to_string(seed));
  sim.seed = static_cast<unsigned>(seed);

  camera_yaml::ReadTrueCameraPoses(p, m, plant, sim);
  m.Require("facilities", "the true pose {x, y, yaw_deg} of every facility, by id");
  ForEachInIdMap(m, "facilities", [&](const std::string& id, const YAML::Node& node, const YAML::Mark& mark, const std::string& path) {
    if (!plant.FindFacility(id)) p.Fail(mark, path, "no facility has the id " + Quoted(id));
    sim.plant_from_facility[id] = ReadPlanarPose(p, node, mark, path, true);
  });
  for (size_t i = 0; i < plant.facilities.size(); ++i)
    if (!sim.plant_from_facility.count(plant.facilities[i].id))
      p.Fail(m.KeyMark("facilities"), m.Sub("facilities"),
             "missing the true pose of facility " + Quoted(plant.facilities[i].id) + " (facilities[" + std::to_string(i) + "]); a simulated plant needs one for every facility");
  ForEachInIdMap(m, "landmarks", [&](const std::string& id, const YAML::Node& node, const YAML::Mark& mark, const std::string& path) {
    bool found = false;
    for (const auto& l : plant.landmarks) found = found || l.id == id;
    if (!found) p.Fail(mark, path, "no landmark has the id " + Quoted(id));
    MapReader lm(p, node, mark, path);
    sim.landmark_true_position[id] = ReadXyz(lm, false);
    lm.Finish();
  });
  if (m.Has("mechanics")) {
    MapReader k(p, m.Value("mechanics"), m.KeyMark("mechanics"), m.Sub("mechanics"));
    ReadMechanics(k, sim.mechanics);
  }
  if (m.Has("imaging")) {
    MapReader k(p, m.Value("imaging"), m.KeyMark("imaging"), m.Sub("imaging"));
    ReadImaging(k, sim.imaging);
  }
  internal::ReadSimulationRealHall(p, m, plant, sim);
  m.Finish();
  plant.simulation = sim;
}

Plant ParseRoot(const Parser& p, const YAML::Node& doc) {
  if (doc.IsNull()) p.Fail(YAML::Mark::null_mark(), "(document)", "expected a plant description, got an empty file");
  MapReader root(p, doc, doc.Mark(), "");
  Plant plant;
  plant.source_path = p.source();
  plant.name = root.Text("name", std::nullopt, true);
  ReadHall(p, root, plant);
  camera_yaml::ReadCameraSections(p, root, plant);
  internal::ReadFloorSection(p, root, plant);
  ReadMarkers(p, root, plant);
  TagRegistry tags(*TagFamilyCodeCount(plant.markers.family));
  ReadLandmarks(p, root, plant, tags);
  ReadFacilities(p, root, plant, tags);
  ReadAmr(p, root, plant);
  ReadSimulation(p, root, plant);
  root.Finish();
  return plant;
}

// ---------------------------------------------------------------------------
// Writing.

std::string Num(double v) { return ShortestDecimal(v); }
std::string Deg(double rad) { return Num(RadToDeg(rad)); }

void EmitXyz(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Key << "x" << YAML::Value << Num(v.x()) << YAML::Key << "y" << YAML::Value << Num(v.y())
      << YAML::Key << "z" << YAML::Value << Num(v.z());
}
void EmitPlanarPose(YAML::Emitter& out, const PlanarPose& pose) {
  out << YAML::Flow << YAML::BeginMap;
  EmitXyz(out, pose.position);
  out << YAML::Key << "yaw_deg" << YAML::Value << Deg(pose.yaw) << YAML::EndMap;
}
void EmitList(YAML::Emitter& out, std::initializer_list<double> values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double v : values) out << Num(v);
  out << YAML::EndSeq;
}

bool Near(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return (a - b).cwiseAbs().maxCoeff() <= 1e-12; }

void EmitLandmarkOrientation(YAML::Emitter& out, const Eigen::Matrix3d& r) {
  auto key = [&](const char* k, const std::string& v) { out << YAML::Key << k << YAML::Value << v; };
  const double yaw_up = std::atan2(r(1, 0), r(0, 0));
  if (Near(r, RotZ(yaw_up))) {
    key("facing", "up");
    key("yaw_deg", Deg(yaw_up));
    return;
  }
  const Eigen::Matrix3d flip = r * RotX(kPi);  // r = Rz(yaw) Rx(pi) <=> r Rx(pi) = Rz(yaw)
  const double yaw_down = std::atan2(flip(1, 0), flip(0, 0));
  if (Near(r, RotZ(yaw_down) * RotX(kPi))) {
    key("facing", "down");
    key("yaw_deg", Deg(yaw_down));
    return;
  }
  const Eigen::Vector3d z = r.col(2);
  const double normal_yaw = std::atan2(z.y(), z.x());
  const double tilt = std::asin(std::clamp(z.z(), -1.0, 1.0));
  if (Near(r, WallTagRotation(normal_yaw, tilt))) {
    key("facing", "wall");
    key("normal_yaw_deg", Deg(normal_yaw));
    if (tilt != 0.0) key("tilt_deg", Deg(tilt));
    return;
  }
  const Eigen::Vector3d rpy = RollPitchYawFromRotation(r);
  key("facing", "custom");
  key("roll_deg", Deg(rpy[0]));
  key("pitch_deg", Deg(rpy[1]));
  key("yaw_deg", Deg(rpy[2]));
}

std::string UnitsName(double units) {
  for (auto [name, v] : {std::pair<const char*, double>{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}, {"ft", 0.3048}})
    if (units == v) return name;
  return Num(units);
}

}  // namespace

const std::vector<std::string>& PlantFileTagFamilies() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : kFamilies) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

std::optional<int> TagFamilyCodeCount(const std::string& family) {
  for (const auto& f : kFamilies)
    if (family == f.name) return f.codes;
  return std::nullopt;
}

Eigen::Matrix3d WallTagRotation(double normal_yaw, double tilt) {
  Eigen::Matrix3d w;
  const double c = std::cos(normal_yaw);
  const double s = std::sin(normal_yaw);
  w.col(0) = Eigen::Vector3d(-s, c, 0.0);
  w.col(1) = Eigen::Vector3d(0.0, 0.0, 1.0);
  w.col(2) = Eigen::Vector3d(c, s, 0.0);
  return w * RotX(-tilt);
}

Eigen::Matrix3d RotationFromRollPitchYaw(double roll, double pitch, double yaw) {
  return RotZ(yaw) * RotY(pitch) * RotX(roll);
}

Eigen::Vector3d RollPitchYawFromRotation(const Eigen::Matrix3d& r) {
  // R = Rz(y) Ry(p) Rx(r): R20 = -sin p, R21 = cos p sin r, R22 = cos p cos r, R10 = sin y cos p, R00 = cos y cos p.
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  if (std::abs(r(2, 0)) < 1.0 - 1e-12) {
    return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0)));
  }
  // Gimbal lock: only yaw -/+ roll is defined; put it all in yaw.
  return Eigen::Vector3d(0.0, pitch, std::atan2(-r(0, 1), r(1, 1)));
}

Result<Plant> ParsePlantYaml(const std::string& text, const std::string& source_name) {
  return ReadYamlDocument<Plant>(text, source_name, ParseRoot);
}

Result<Plant> LoadPlantFile(const std::filesystem::path& path) {
  auto text = ReadFile(path);
  if (!text.ok()) return text.error();
  auto plant = ParsePlantYaml(*text, path.string());
  if (!plant.ok()) return plant;
  for (size_t i = 0; i < plant->facilities.size(); ++i) {
    const auto& f = plant->facilities[i];
    if (f.shape.kind != Shape::Kind::kModel) continue;
    const std::filesystem::path model = path.parent_path() / f.shape.model_path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(model, ec))
      return MakeError(ErrorCode::kNotFound, path.string() + ": facilities[" + std::to_string(i) + "] (" + f.id +
                                                 ").model.file: no such file " + Quoted(model.string()));
  }
  PS_RETURN_IF_ERROR(ValidateScene(*plant));
  return plant;
}

namespace {

void EmitKeyValue(YAML::Emitter& out, const char* key, const std::string& value) {
  out << YAML::Key << key << YAML::Value << value;
}

void EmitHall(YAML::Emitter& out, const Plant& plant) {
  out << YAML::Key << "hall" << YAML::Value << YAML::BeginMap;
  EmitKeyValue(out, "name", plant.hall_name);
  EmitKeyValue(out, "length", Num(plant.hall.length));
  EmitKeyValue(out, "width", Num(plant.hall.width));
  EmitKeyValue(out, "height", Num(plant.hall.height));
  if (!plant.hall.columns.empty()) {
    out << YAML::Key << "columns" << YAML::Value << YAML::BeginSeq;
    for (const auto& c : plant.hall.columns) {
      out << YAML::Flow << YAML::BeginMap;
      EmitKeyValue(out, "id", c.id);
      EmitKeyValue(out, "x", Num(c.centre.x()));
      EmitKeyValue(out, "y", Num(c.centre.y()));
      out << YAML::Key << "size" << YAML::Value;
      EmitList(out, {c.size.x(), c.size.y()});
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
}

void EmitCameraAndMarkers(YAML::Emitter& out, const Plant& plant) {
  camera_yaml::EmitCameraSections(out, plant);
  out << YAML::Key << "markers" << YAML::Value << YAML::BeginMap;
  EmitKeyValue(out, "family", plant.markers.family);
  EmitKeyValue(out, "size", Num(plant.markers.size));
  EmitKeyValue(out, "edge", plant.markers.edge == TagSizeEdge::kOuter ? "outer" : "border");
  internal::EmitMarkerPrintScale(out, plant.markers);
  out << YAML::EndMap;
}

void EmitLandmarks(YAML::Emitter& out, const Plant& plant) {
  out << YAML::Key << "landmarks" << YAML::Value << YAML::BeginSeq;
  for (const auto& l : plant.landmarks) {
    out << YAML::BeginMap;
    EmitKeyValue(out, "id", l.id);
    out << YAML::Key << "tag_id" << YAML::Value << l.tag_id;
    EmitXyz(out, l.position);
    EmitKeyValue(out, "survey_sigma", Num(l.survey_sigma));
    EmitLandmarkOrientation(out, l.plant_from_tag_rotation);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void EmitShape(YAML::Emitter& out, const Shape& shape) {
  if (shape.kind == Shape::Kind::kBox) {
    out << YAML::Key << "box" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "size" << YAML::Value;
    EmitList(out, {shape.size.x(), shape.size.y(), shape.size.z()});
    out << YAML::Key << "origin" << YAML::Value;
    EmitList(out, {shape.origin.x(), shape.origin.y(), shape.origin.z()});
    out << YAML::EndMap;
  } else {
    out << YAML::Key << "model" << YAML::Value << YAML::Flow << YAML::BeginMap;
    EmitKeyValue(out, "file", shape.model_path);
    EmitKeyValue(out, "units", UnitsName(shape.units));
    EmitKeyValue(out, "up_axis", shape.up_axis);
    out << YAML::EndMap;
  }
}

void EmitFacility(YAML::Emitter& out, const Facility& f) {
  out << YAML::BeginMap;
  EmitKeyValue(out, "id", f.id);
  EmitKeyValue(out, "name", f.name);
  EmitKeyValue(out, "kind", f.kind);
  out << YAML::Key << "tag_id" << YAML::Value << f.tag_id;
  out << YAML::Key << "marker" << YAML::Value;
  EmitPlanarPose(out, f.facility_from_marker);
  EmitShape(out, f.shape);
  if (!f.stations.empty()) {
    out << YAML::Key << "stations" << YAML::Value << YAML::BeginSeq;
    for (const auto& s : f.stations) {
      out << YAML::Flow << YAML::BeginMap;
      EmitKeyValue(out, "id", s.id);
      EmitKeyValue(out, "kind", s.kind);
      EmitXyz(out, s.facility_from_station.position);
      EmitKeyValue(out, "yaw_deg", Deg(s.facility_from_station.yaw));
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (f.expected_plant_from_facility) {
    out << YAML::Key << "expected_pose" << YAML::Value;
    EmitPlanarPose(out, *f.expected_plant_from_facility);
  }
  internal::EmitFacilityHeightAndMounting(out, f);
  out << YAML::EndMap;
}

void EmitAmr(YAML::Emitter& out, const Plant& plant) {
  if (!plant.amr_given) return;
  out << YAML::Key << "amr" << YAML::Value << YAML::BeginMap;
  EmitKeyValue(out, "width", Num(plant.amr.width));
  EmitKeyValue(out, "length", Num(plant.amr.length));
  EmitKeyValue(out, "safety_margin", Num(plant.amr.safety_margin));
  out << YAML::EndMap;
}

// The simulation's truth: camera pose, facility poses, moved landmarks.
void EmitSimulationTruth(YAML::Emitter& out, const Plant& plant, const SimulationSpec& sim) {
  out << YAML::Key << "seed" << YAML::Value << sim.seed;
  camera_yaml::EmitTrueCameraPoses(out, plant, sim);
  out << YAML::Key << "facilities" << YAML::Value << YAML::BeginMap;
  for (const auto& f : plant.facilities) {
    auto it = sim.plant_from_facility.find(f.id);
    if (it == sim.plant_from_facility.end()) continue;
    out << YAML::Key << f.id << YAML::Value;
    EmitPlanarPose(out, it->second);
  }
  out << YAML::EndMap;
  if (!sim.landmark_true_position.empty()) {
    out << YAML::Key << "landmarks" << YAML::Value << YAML::BeginMap;
    for (const auto& [id, pos] : sim.landmark_true_position) {
      out << YAML::Key << id << YAML::Value << YAML::Flow << YAML::BeginMap;
      EmitXyz(out, pos);
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
}

// The virtual camera's mechanics and imaging models.
void EmitSimulationModels(YAML::Emitter& out, const SimulationSpec& sim) {
  const MechanicsModel& k = sim.mechanics;
  out << YAML::Key << "mechanics" << YAML::Value << YAML::BeginMap;
  for (auto [key, v] : std::initializer_list<std::pair<const char*, double>>{
           {"pan_backlash_deg", k.pan_backlash_deg},
           {"tilt_backlash_deg", k.tilt_backlash_deg},
           {"repeatability_at_full_speed_deg", k.repeatability_at_full_speed_deg},
           {"repeatability_at_min_speed_deg", k.repeatability_at_min_speed_deg},
           {"tilt_error_slope", k.tilt_error_slope},
           {"tilt_error_offset_deg", k.tilt_error_offset_deg},
           {"tilt_axis_offset_deg", k.tilt_axis_offset_deg},
           {"pan_offset_deg", k.pan_offset_deg},
           {"readout_resolution_deg", k.readout_resolution_deg},
           {"min_speed_deg_s", k.min_speed_deg_s},
           {"max_speed_deg_s", k.max_speed_deg_s},
           {"acceleration_deg_s2", k.acceleration_deg_s2},
           {"settle_time_s", k.settle_time_s},
           {"zoom_travel_time_s", k.zoom_travel_time_s},
           {"command_latency_s", k.command_latency_s},
           {"frame_rate_hz", k.frame_rate_hz},
           {"stream_latency_s", k.stream_latency_s},
           {"rest_report_lead_s", k.rest_report_lead_s}})
    EmitKeyValue(out, key, Num(v));
  out << YAML::EndMap;
  const ImagingModel& im = sim.imaging;
  out << YAML::Key << "imaging" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "width" << YAML::Value << im.width;
  out << YAML::Key << "height" << YAML::Value << im.height;
  EmitKeyValue(out, "hfov_wide_deg", Num(im.hfov_wide_deg));
  EmitKeyValue(out, "hfov_tele_deg", Num(im.hfov_tele_deg));
  EmitKeyValue(out, "defocus_blur_px", Num(im.defocus_blur_px));
  EmitKeyValue(out, "noise_sigma", Num(im.noise_sigma));
  EmitKeyValue(out, "exposure_variation", Num(im.exposure_variation));
  out << YAML::Key << "jpeg_quality" << YAML::Value << im.jpeg_quality;
  EmitKeyValue(out, "response", im.response);
  EmitKeyValue(out, "exposure", Num(im.exposure));
  EmitKeyValue(out, "contrast", Num(im.contrast));
  EmitKeyValue(out, "exposure_time_s", Num(im.exposure_time_s));
  EmitKeyValue(out, "autofocus_time_s", Num(im.autofocus_time_s));
  out << YAML::EndMap;
}

}  // namespace

std::string ToPlantYaml(const Plant& plant) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::BeginMap;
  EmitKeyValue(out, "name", plant.name);
  EmitHall(out, plant);
  internal::EmitFloorSection(out, plant);
  EmitCameraAndMarkers(out, plant);
  EmitLandmarks(out, plant);
  out << YAML::Key << "facilities" << YAML::Value << YAML::BeginSeq;
  for (const auto& f : plant.facilities) EmitFacility(out, f);
  out << YAML::EndSeq;
  EmitAmr(out, plant);
  if (plant.simulation) {
    out << YAML::Key << "simulation" << YAML::Value << YAML::BeginMap;
    EmitSimulationTruth(out, plant, *plant.simulation);
    internal::EmitSimulationRealHall(out, *plant.simulation);
    EmitSimulationModels(out, *plant.simulation);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  PS_CHECK(out.good(), std::string("yaml-cpp emitter: ") + out.GetLastError());
  return std::string("# plantshadow plant file (docs/plant-file.md): lengths in metres, angles in degrees\n") +
         out.c_str() + "\n";
}

Status SavePlantFile(const std::filesystem::path& path, const Plant& plant) {
  return WriteFileAtomically(path, ToPlantYaml(plant));
}

}  // namespace plantshadow
