// AMR stations recomputed from the captured layout.
//
//   plant_from_station = plant_from_facility (captured) * facility_from_station (plant file)
// with the covariance of (x, y, yaw) propagated to first order:
//   Σ_station = J Σ_facility Jᵀ,  J = [1 0 -(sinψ dx + cosψ dy); 0 1 (cosψ dx - sinψ dy); 0 0 1],
// (dx, dy) = facility_from_station's position, ψ the facility's yaw.
// Stations of facilities that were not found are listed without a pose.
//
// Written as
//   stations.yaml      our own list (docs/exports.md), degrees for angles;
//   stations.lif.json  VDMA "Layout Interchange Format" (LIF) 1.0.0
//                      (VDMA Fachverband Fördertechnik und Intralogistik,
//                      https://github.com/Intralogistics-2X-LIF/Layout-Interchange-Format):
//                      metaInformation, one layout with one node per station
//                      (nodePosition x, y; vehicleTypeNodeProperties theta in rad)
//                      and one station per station (interactionNodeIds,
//                      stationPosition x, y, theta); with a route graph
//                      (amr_routes.h) its waypoints as nodes too and its edges,
//                      one per direction (edgeId "<from>--<to>",
//                      vehicleTypeEdgeProperties rotationAllowed true). Only found
//                      stations appear in LIF. layoutVersion is a counting
//                      integer string (LIF: "incremented with each change,
//                      starting at '1'"): NextLayoutVersion.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/planar_pose.h"
#include "plantshadow/plant/plant.h"
#include "plantshadow/model/shadow.h"

namespace plantshadow {

struct StationPose {
  std::string id;
  std::string facility_id;
  std::string kind;  // source | target | both
  bool found = false;
  PlanarPose plant_from_station;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, yaw)
};

struct RouteGraph;
struct StationClearance;

struct StationsOptions {
  std::string vehicle_type_id = "amr";  // LIF vehicleTypeId
  std::string map_id = "map";           // LIF mapId (the Nav2 map)
  int layout_version = 1;               // LIF layoutVersion (written as a string), >= 1
  Status Check() const;
};

Result<std::vector<StationPose>> ComputeStations(const Plant& plant, const Shadow& shadow);

// With `clearances` (CheckStationClearance), each found station also gets
// clearance_m, keepout_clearance_m, required_clearance_m and clearance_ok.
std::string StationsToYaml(const std::vector<StationPose>& stations, const Shadow& shadow,
                           const std::vector<StationClearance>* clearances = nullptr);
std::string StationsToLifJson(const std::vector<StationPose>& stations, const Plant& plant, const Shadow& shadow,
                              const StationsOptions& options, const RouteGraph* graph = nullptr);

// The layoutVersion for `next_lif` given the file it replaces: the previous
// version when the layouts are equal apart from layoutVersion, the previous + 1
// when they differ, 1 when there is no previous file or it holds no integer
// version (then the count starts again).
int NextLayoutVersion(const std::string& previous_lif, const std::string& next_lif);

// facilities.csv: one row per facility of the shadow (found or not), RFC 4180
// quoting, LF line ends (like every CSV plantshadow writes).
//   id,name,kind,tag_id,found,x_m,y_m,z_m,yaw_deg,sigma_x_mm,sigma_y_mm,sigma_xy_mm,sigma_yaw_deg,observations,base_planned_mm,base_measured_mm,base_sigma_mm,height_off_plan
// sigma_xy_mm = sqrt(sigma_x^2 + sigma_y^2), the radial position uncertainty.
std::string FacilitiesToCsv(const Shadow& shadow);

}  // namespace plantshadow
