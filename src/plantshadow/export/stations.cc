#include "plantshadow/export/stations.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "plantshadow/core/decimal.h"
#include "plantshadow/core/units.h"
#include "plantshadow/export/amr_routes.h"

namespace plantshadow {
namespace {

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

Status StationsOptions::Check() const {
  if (vehicle_type_id.empty()) return MakeError(ErrorCode::kInvalidArgument, "stations vehicle_type_id: expected a name");
  if (map_id.empty()) return MakeError(ErrorCode::kInvalidArgument, "stations map_id: expected a name");
  if (layout_version < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "stations layout_version: expected a count >= 1, got " + std::to_string(layout_version));
  }
  return Status::Ok();
}

Result<std::vector<StationPose>> ComputeStations(const Plant& plant, const Shadow& shadow) {
  std::vector<StationPose> out;
  for (const Facility& f : plant.facilities) {
    const FacilityResult* r = shadow.FindFacility(f.id);
    for (const Station& s : f.stations) {
      StationPose p;
      p.id = s.id;
      p.facility_id = f.id;
      p.kind = s.kind;
      p.found = r != nullptr && r->found;
      if (p.found) {
        p.plant_from_station = r->plant_from_facility * s.facility_from_station;
        const double c = std::cos(r->plant_from_facility.yaw);
        const double sn = std::sin(r->plant_from_facility.yaw);
        const double dx = s.facility_from_station.position.x();
        const double dy = s.facility_from_station.position.y();
        Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
        j(0, 2) = -(sn * dx + c * dy);
        j(1, 2) = c * dx - sn * dy;
        p.covariance = j * r->covariance * j.transpose();
      }
      out.push_back(p);
    }
  }
  return out;
}

std::string StationsToYaml(const std::vector<StationPose>& stations, const Shadow& shadow,
                           const std::vector<StationClearance>* clearances) {
  YAML::Emitter y;
  y << YAML::Comment("AMR stations recomputed from the captured layout (plantshadow). Plant frame, metres, degrees.");
  y << YAML::BeginMap;
  y << YAML::Key << "plant" << YAML::Value << shadow.plant_name;
  y << YAML::Key << "captured_at" << YAML::Value << shadow.captured_at;
  y << YAML::Key << "frame" << YAML::Value << "plant";
  y << YAML::Key << "stations" << YAML::Value << YAML::BeginSeq;
  for (const StationPose& s : stations) {
    y << YAML::BeginMap;
    y << YAML::Key << "id" << YAML::Value << s.id;
    y << YAML::Key << "facility" << YAML::Value << s.facility_id;
    y << YAML::Key << "kind" << YAML::Value << s.kind;
    y << YAML::Key << "found" << YAML::Value << s.found;
    if (s.found) {
      y << YAML::Key << "x" << YAML::Value << ShortestDecimal(s.plant_from_station.position.x());
      y << YAML::Key << "y" << YAML::Value << ShortestDecimal(s.plant_from_station.position.y());
      y << YAML::Key << "z" << YAML::Value << ShortestDecimal(s.plant_from_station.position.z());
      y << YAML::Key << "yaw_deg" << YAML::Value << ShortestDecimal(RadToDeg(s.plant_from_station.yaw));
      y << YAML::Key << "sigma_x" << YAML::Value << ShortestDecimal(std::sqrt(std::max(0.0, s.covariance(0, 0))));
      y << YAML::Key << "sigma_y" << YAML::Value << ShortestDecimal(std::sqrt(std::max(0.0, s.covariance(1, 1))));
      y << YAML::Key << "sigma_yaw_deg" << YAML::Value << ShortestDecimal(RadToDeg(std::sqrt(std::max(0.0, s.covariance(2, 2)))));
      for (const StationClearance& c : clearances ? *clearances : std::vector<StationClearance>()) {
        if (c.station_id != s.id) continue;
        const auto mm = [](double v) { return ShortestDecimal(std::round(v * 1000.0) / 1000.0); };
        y << YAML::Key << "clearance_m" << YAML::Value << mm(c.costmap_clearance);
        y << YAML::Key << "keepout_clearance_m" << YAML::Value << mm(c.keepout_clearance);
        y << YAML::Key << "required_clearance_m" << YAML::Value << mm(c.required);
        y << YAML::Key << "clearance_ok" << YAML::Value << c.ok;
      }
    }
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

namespace {

nlohmann::json LifNode(const std::string& id, const std::string& description, const Eigen::Vector2d& xy,
                       const std::optional<double>& theta, const StationsOptions& options) {
  nlohmann::json props = {{"vehicleTypeId", options.vehicle_type_id}, {"actions", nlohmann::json::array()}};
  if (theta) props["theta"] = *theta;
  return {{"nodeId", id},
          {"nodeName", id},
          {"nodeDescription", description},
          {"mapId", options.map_id},
          {"nodePosition", {{"x", xy.x()}, {"y", xy.y()}}},
          {"vehicleTypeNodeProperties", nlohmann::json::array({props})}};
}

nlohmann::json LifEdges(const RouteGraph& graph, const StationsOptions& options) {
  nlohmann::json edges = nlohmann::json::array();
  for (const RouteEdge& e : graph.edges) {
    const std::string& a = graph.nodes[static_cast<size_t>(e.from)].id;
    const std::string& b = graph.nodes[static_cast<size_t>(e.to)].id;
    for (const auto& [s, t] : {std::make_pair(a, b), std::make_pair(b, a)}) {
      edges.push_back({{"edgeId", s + "--" + t},
                       {"edgeName", s + "--" + t},
                       {"edgeDescription", "free-space route, length " + ShortestDecimal(std::round(e.length * 1000) / 1000) + " m"},
                       {"startNodeId", s},
                       {"endNodeId", t},
                       {"vehicleTypeEdgeProperties",
                        nlohmann::json::array({{{"vehicleTypeId", options.vehicle_type_id},
                                                {"rotationAllowed", true},
                                                {"actions", nlohmann::json::array()}}})}});
    }
  }
  return edges;
}

}  // namespace

std::string StationsToLifJson(const std::vector<StationPose>& stations, const Plant& plant, const Shadow& shadow,
                              const StationsOptions& options, const RouteGraph* graph) {
  using nlohmann::json;
  json nodes = json::array();
  json lif_stations = json::array();
  for (const StationPose& s : stations) {
    if (!s.found) continue;
    const double x = s.plant_from_station.position.x();
    const double y = s.plant_from_station.position.y();
    const double theta = s.plant_from_station.yaw;
    const std::string what = s.kind + " station of facility " + s.facility_id;
    nodes.push_back(LifNode(s.id, what, {x, y}, theta, options));
    lif_stations.push_back({{"stationId", s.id},
                            {"interactionNodeIds", json::array({s.id})},
                            {"stationName", s.id},
                            {"stationDescription", what},
                            {"stationHeight", s.plant_from_station.position.z()},
                            {"stationPosition", {{"x", x}, {"y", y}, {"theta", theta}}}});
  }
  if (graph) {
    for (const RouteNode& n : graph->nodes) {
      if (n.station_id.empty()) nodes.push_back(LifNode(n.id, "route waypoint", n.position, std::nullopt, options));
    }
  }
  json layout = {{"layoutId", plant.name.empty() ? "plant" : plant.name},
                 {"layoutName", plant.name},
                 {"layoutVersion", std::to_string(options.layout_version)},
                 {"layoutLevelId", "0"},
                 {"layoutDescription", "captured by plantshadow from " + shadow.camera},
                 {"nodes", nodes},
                 {"edges", graph ? LifEdges(*graph, options) : json::array()},
                 {"stations", lif_stations}};
  json doc = {{"metaInformation",
               {{"projectIdentification", plant.name},
                {"creator", "plantshadow 0.1.0"},
                {"exportTimestamp", shadow.captured_at},
                {"lifVersion", "1.0.0"}}},
              {"layouts", json::array({layout})}};
  return doc.dump(2) + "\n";
}

int NextLayoutVersion(const std::string& previous_lif, const std::string& next_lif) {
  const auto prev = nlohmann::json::parse(previous_lif, nullptr, false);
  const auto next = nlohmann::json::parse(next_lif, nullptr, false);
  const auto layout_of = [](const nlohmann::json& doc) -> const nlohmann::json* {
    if (!doc.is_object() || !doc.contains("layouts") || !doc["layouts"].is_array() || doc["layouts"].empty()) return nullptr;
    return &doc["layouts"][0];
  };
  const nlohmann::json* p = layout_of(prev);
  const nlohmann::json* n = layout_of(next);
  if (p == nullptr || n == nullptr || !p->contains("layoutVersion") || !(*p)["layoutVersion"].is_string()) return 1;
  const std::string text = (*p)["layoutVersion"].get<std::string>();
  int version = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), version);
  if (ec != std::errc() || end != text.data() + text.size() || version < 1) return 1;
  nlohmann::json a = *p;
  nlohmann::json b = *n;
  a.erase("layoutVersion");
  b.erase("layoutVersion");
  return a == b ? version : version + 1;
}

std::string FacilitiesToCsv(const Shadow& shadow) {
  std::ostringstream out;
  out << "id,name,kind,tag_id,found,x_m,y_m,z_m,yaw_deg,sigma_x_mm,sigma_y_mm,sigma_xy_mm,sigma_yaw_deg,observations,"
         "base_planned_mm,base_measured_mm,base_sigma_mm,height_off_plan\n";
  for (const FacilityResult& f : shadow.facilities) {
    out << CsvField(f.id) << ',' << CsvField(f.name) << ',' << CsvField(f.kind) << ',' << f.tag_id << ','
        << (f.found ? "true" : "false");
    if (f.found) {
      const auto& p = f.plant_from_facility;
      out << ',' << ShortestDecimal(p.position.x()) << ',' << ShortestDecimal(p.position.y()) << ',' << ShortestDecimal(p.position.z()) << ','
          << ShortestDecimal(RadToDeg(p.yaw)) << ',' << ShortestDecimal(1e3 * f.SigmaX()) << ',' << ShortestDecimal(1e3 * f.SigmaY()) << ','
          << ShortestDecimal(1e3 * f.SigmaXy()) << ',' << ShortestDecimal(RadToDeg(f.SigmaYaw()));
    } else {
      out << ",,,,,,,,";
    }
    out << ',' << f.observations;
    if (f.height) {
      out << ',' << ShortestDecimal(1e3 * f.height->planned_base) << ',' << ShortestDecimal(1e3 * f.height->measured_base)
          << ',' << ShortestDecimal(1e3 * f.height->sigma) << ',' << (f.height->off_plan ? "true" : "false");
    } else {
      out << ",,,,";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace plantshadow
