#include "plantshadow/export/stations.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "plantshadow/testing/export_test_util.h"

namespace plantshadow {
namespace {

TEST(StationsTest, RecomputedFromTheCapturedFacilityPose) {
  Plant plant;
  Shadow shadow;
  testing::SmallPlant(&plant, &shadow);
  auto stations = ComputeStations(plant, shadow);
  ASSERT_TRUE(stations.ok());
  ASSERT_EQ(stations->size(), 1u);
  const StationPose& s = stations->front();
  EXPECT_EQ(s.id, "B1-in");
  EXPECT_TRUE(s.found);
  // B1 at (5, 4) yaw 30 deg; the station 1 m ahead on its x axis, facing back.
  EXPECT_NEAR(s.plant_from_station.position.x(), 5.0 + std::cos(DegToRad(30)), 1e-12);
  EXPECT_NEAR(s.plant_from_station.position.y(), 4.0 + std::sin(DegToRad(30)), 1e-12);
  EXPECT_NEAR(s.plant_from_station.yaw, DegToRad(-150.0), 1e-12);
  // σ_yaw moves a station 1 m away sideways: var_xy += (1 m)² var_yaw along the tangent.
  const double var_yaw = shadow.facilities[0].covariance(2, 2);
  EXPECT_NEAR(s.covariance(0, 0), 4e-6 + std::pow(std::sin(DegToRad(30)), 2) * var_yaw, 1e-15);
  EXPECT_NEAR(s.covariance(1, 1), 9e-6 + std::pow(std::cos(DegToRad(30)), 2) * var_yaw, 1e-15);
  EXPECT_NEAR(s.covariance(2, 2), var_yaw, 1e-18);

  const YAML::Node y = YAML::Load(StationsToYaml(*stations, shadow));
  EXPECT_EQ(y["stations"][0]["id"].as<std::string>(), "B1-in");
  EXPECT_EQ(y["stations"][0]["facility"].as<std::string>(), "B1");
  EXPECT_NEAR(y["stations"][0]["yaw_deg"].as<double>(), -150.0, 1e-9);
  EXPECT_NEAR(y["stations"][0]["x"].as<double>(), s.plant_from_station.position.x(), 1e-15);
}

TEST(StationsTest, LifHasNodesAndStationsOfTheFoundOnes) {
  Plant plant;
  Shadow shadow;
  testing::SmallPlant(&plant, &shadow);
  Station lost;
  lost.id = "F3-out";
  plant.facilities[2].stations.push_back(lost);
  auto stations = ComputeStations(plant, shadow);
  ASSERT_TRUE(stations.ok());
  ASSERT_EQ(stations->size(), 2u);
  EXPECT_FALSE((*stations)[1].found);
  const auto lif = nlohmann::json::parse(StationsToLifJson(*stations, plant, shadow, StationsOptions()));
  EXPECT_EQ(lif["metaInformation"]["lifVersion"], "1.0.0");
  const auto& layout = lif["layouts"][0];
  ASSERT_EQ(layout["nodes"].size(), 1u);
  ASSERT_EQ(layout["stations"].size(), 1u);
  EXPECT_EQ(layout["stations"][0]["interactionNodeIds"][0], layout["nodes"][0]["nodeId"]);
  EXPECT_NEAR(layout["stations"][0]["stationPosition"]["theta"].get<double>(), DegToRad(-150.0), 1e-12);
  EXPECT_NEAR(layout["nodes"][0]["nodePosition"]["x"].get<double>(), (*stations)[0].plant_from_station.position.x(), 1e-15);
  EXPECT_EQ(layout["nodes"][0]["vehicleTypeNodeProperties"][0]["vehicleTypeId"], "amr");
}

TEST(FacilitiesCsvTest, OneRowPerFacilityQuotedWhereNeeded) {
  Plant plant;
  Shadow shadow;
  testing::SmallPlant(&plant, &shadow);
  shadow.facilities[0].name = "Press, \"big\"";
  const std::string csv = FacilitiesToCsv(shadow);
  std::istringstream in(csv);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("id,name,kind,tag_id,found,x_m,y_m", 0), 0u);
  const std::string row1 = "B1,\"Press, \"\"big\"\"\",machine,1,true,5,4,0,";
  ASSERT_EQ(lines[1].rfind(row1, 0), 0u) << lines[1];
  EXPECT_NEAR(std::stod(lines[1].substr(row1.size())), 30.0, 1e-12);  // yaw_deg
  // sigma_x 2 mm, sigma_y 3 mm, sigma_xy sqrt(13) mm
  const size_t sigmas = lines[1].find(",2,3,");
  ASSERT_NE(sigmas, std::string::npos) << lines[1];
  EXPECT_NEAR(std::stod(lines[1].substr(sigmas + 5)), std::sqrt(13.0), 1e-12) << lines[1];
  EXPECT_EQ(lines[3].rfind("F3,Box F3,,3,false,,,,,,,,,0", 0), 0u) << lines[3];
  EXPECT_EQ(lines[1].substr(lines[1].size() - 4), ",,,,") << lines[1];  // height not measured
  EXPECT_NE(lines[0].find(",observations,base_planned_mm,base_measured_mm,base_sigma_mm,height_off_plan"), std::string::npos);
  shadow.facilities[0].height = FacilityHeight{0.0, 0.0075, 0.098, 0.008, true};
  const std::string with_height = FacilitiesToCsv(shadow);
  EXPECT_NE(with_height.find(",0,98,8,true\n"), std::string::npos) << with_height;
}

}  // namespace
}  // namespace plantshadow
