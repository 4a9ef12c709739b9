#include "plantshadow/plant/scenarios.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/plant_file.h"

namespace plantshadow {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The camera's deviation from looking straight down: angle between C's +z and plant -z.
double MountingTilt(const Plant& p) {
  const Eigen::Vector3d z = p.simulation->plant_from_camera.RotationMatrix().col(2);
  return std::acos(std::clamp(-z.z(), -1.0, 1.0));
}

// The facility's box footprint corners in the plant (true pose).
std::vector<Eigen::Vector2d> Footprint(const Plant& p, const Facility& f) {
  const PlanarPose pose = p.simulation->plant_from_facility.at(f.id);
  std::vector<Eigen::Vector2d> corners;
  for (double sx : {-0.5, 0.5})
    for (double sy : {-0.5, 0.5}) {
      const Eigen::Vector3d c = f.shape.origin + Eigen::Vector3d(sx * f.shape.size.x(), sy * f.shape.size.y(), 0.0);
      corners.push_back((pose * c).head<2>());
    }
  return corners;
}

bool InsideFootprint(const Plant& p, const Facility& f, const Eigen::Vector2d& xy) {
  const PlanarPose pose = p.simulation->plant_from_facility.at(f.id);
  const Eigen::Vector3d q = Inverse(pose) * Eigen::Vector3d(xy.x(), xy.y(), 0.0) - f.shape.origin;
  return std::abs(q.x()) < f.shape.size.x() / 2 && std::abs(q.y()) < f.shape.size.y() / 2;
}

TEST(Scenarios, NamesAreTheThreeBuiltIns) {
  EXPECT_THAT(ScenarioNames(), ElementsAre("large-hall", "learning-factory", "paper-line", "plant-site"));
  auto missing = ScenarioYaml("moon-base");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_THAT(missing.error().message, HasSubstr("no built-in scenario \"moon-base\" (known: large-hall, learning-factory, paper-line, plant-site)"));
  EXPECT_FALSE(LoadScenario("moon-base").ok());
}

TEST(Scenarios, EmbeddedTextIsTheSourceFile) {
  for (const auto& name : ScenarioNames()) {
    auto file = ReadFile(std::string(PLANTSHADOW_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    ASSERT_TRUE(file.ok()) << file.error().ToString();
    EXPECT_EQ(*ScenarioYaml(name), *file) << name;
  }
}

TEST(Scenarios, AllLoadValidateRoundTripAndHaveNoOverlappingFacilities) {
  for (const auto& name : ScenarioNames()) {
    SCOPED_TRACE(name);
    auto plant = LoadScenario(name);
    ASSERT_TRUE(plant.ok()) << plant.error().ToString();
    EXPECT_EQ(plant->source_path, "scenario:" + name);
    ASSERT_TRUE(plant->simulation.has_value());
    EXPECT_TRUE(ValidateScene(*plant).ok());
    // Through ToPlantYaml and back: same plant (spot checks; plant_file_test has the full comparison).
    auto again = ParsePlantYaml(ToPlantYaml(*plant), "again");
    ASSERT_TRUE(again.ok()) << again.error().ToString();
    ASSERT_EQ(again->facilities.size(), plant->facilities.size());
    EXPECT_EQ(again->facilities.back().facility_from_marker.position, plant->facilities.back().facility_from_marker.position);
    EXPECT_LT((again->simulation->plant_from_camera.RotationMatrix() - plant->simulation->plant_from_camera.RotationMatrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    // No two facility footprints overlap (corner test), and every box has its mark on the top face.
    for (const auto& a : plant->facilities) {
      ASSERT_EQ(a.shape.kind, Shape::Kind::kBox) << a.id;
      EXPECT_NEAR(a.facility_from_marker.position.z(), a.shape.origin.z() + a.shape.size.z(), 1e-9) << a.id;
      for (const auto& b : plant->facilities) {
        if (&a == &b) continue;
        for (const auto& corner : Footprint(*plant, a)) EXPECT_FALSE(InsideFootprint(*plant, b, corner)) << a.id << " overlaps " << b.id;
      }
      // The facility's true pose is within 5 cm / 2 deg of the plan, except where a scenario says it moved.
      if (a.expected_plant_from_facility && a.id != "TC1") {
        const PlanarPose truth = plant->simulation->plant_from_facility.at(a.id);
        EXPECT_LT((truth.position - a.expected_plant_from_facility->position).norm(), 0.05) << a.id;
        EXPECT_LT(std::abs(WrapAngle(truth.yaw - a.expected_plant_from_facility->yaw)), DegToRad(2.0)) << a.id;
      }
    }
  }
}

TEST(Scenarios, PaperLineFollowsSection42) {
  auto plant = LoadScenario("paper-line");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  const Plant& p = *plant;
  EXPECT_EQ(p.markers.family, "tagStandard52h13");
  EXPECT_EQ(p.markers.size, 0.1);
  EXPECT_EQ(p.markers.edge, TagSizeEdge::kOuter);
  const Eigen::Vector3d camera = p.simulation->plant_from_camera.translation;
  EXPECT_NEAR(camera.z(), 7.0, 0.1);
  EXPECT_NEAR(camera.x(), p.hall.length / 2, 1.0);
  EXPECT_NEAR(camera.y(), p.hall.width / 2, 1.0);
  const double tilt = MountingTilt(p);
  EXPECT_GT(tilt, DegToRad(0.5));
  EXPECT_LT(tilt, DegToRad(1.0));
  const double camera_yaw = YawOf(p.simulation->plant_from_camera.RotationMatrix());
  EXPECT_GT(std::abs(camera_yaw), DegToRad(10));
  ASSERT_EQ(p.landmarks.size(), 5u);
  for (const auto& l : p.landmarks) {
    EXPECT_NEAR(l.position.z(), 3.0, 0.1) << l.id;
    EXPECT_NEAR(l.plant_from_tag_rotation.col(2).z(), 0.0, 1e-12) << l.id;  // vertical tags on walls/columns
  }
  ASSERT_EQ(p.facilities.size(), 8u);
  for (size_t i = 0; i < p.facilities.size(); ++i) {
    const Facility& f = p.facilities[i];
    ASSERT_TRUE(f.expected_plant_from_facility.has_value());
    EXPECT_NEAR(std::abs(f.expected_plant_from_facility->yaw), kPi, 1e-12) << f.id;
    EXPECT_EQ(f.expected_plant_from_facility->position.x(), p.facilities[0].expected_plant_from_facility->position.x());
    if (i > 0) {
      EXPECT_NEAR(f.expected_plant_from_facility->position.y() - p.facilities[i - 1].expected_plant_from_facility->position.y(), 2.5, 1e-12);
    }
    EXPECT_NEAR(f.shape.size.z(), 1.0, 0.16) << f.id;
  }
}

TEST(Scenarios, LearningFactoryIsAMixedAssemblyArea) {
  auto plant = LoadScenario("learning-factory");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  const Plant& p = *plant;
  EXPECT_EQ(p.hall.length, 25.0);
  EXPECT_EQ(p.hall.width, 18.0);
  EXPECT_EQ(p.hall.height, 6.0);
  EXPECT_GE(p.hall.columns.size(), 2u);
  EXPECT_GE(p.landmarks.size(), 6u);
  EXPECT_LE(p.landmarks.size(), 8u);
  EXPECT_GE(p.facilities.size(), 15u);
  EXPECT_LE(p.facilities.size(), 25u);
  std::set<std::string> kinds;
  std::set<double> yaws;
  size_t with_stations = 0;
  std::set<std::string> station_kinds;
  for (const auto& f : p.facilities) {
    kinds.insert(f.kind);
    yaws.insert(std::round(RadToDeg(p.simulation->plant_from_facility.at(f.id).yaw)));
    if (!f.stations.empty()) ++with_stations;
    for (const auto& s : f.stations) station_kinds.insert(s.kind);
  }
  for (const char* kind : {"table", "conveyor", "shelf", "rack", "press", "packing", "quality-check"})
    EXPECT_TRUE(kinds.count(kind)) << kind;
  EXPECT_GE(yaws.size(), 5u);
  EXPECT_GE(with_stations, 5u);
  EXPECT_TRUE(station_kinds.count("source"));
  EXPECT_TRUE(station_kinds.count("target"));
}

TEST(Scenarios, LargeHallHasEnoughMarks) {
  auto plant = LoadScenario("large-hall");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  EXPECT_GE(plant->facilities.size(), 200u);
  EXPECT_GE(plant->landmarks.size(), 8u);
  EXPECT_GE(plant->hall.length, 60.0);
  EXPECT_NEAR(plant->simulation->plant_from_camera.translation.z(), 9.0, 0.5);
}

// Issue 15: a site of several halls' size, several cameras, overlap and single-camera landmarks.
TEST(Scenarios, PlantSiteHasSixCamerasAndLandmarksOneOrSeveralReach) {
  auto plant = LoadScenario("plant-site");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  EXPECT_GE(plant->hall.length, 100.0);
  EXPECT_GE(plant->hall.width, 60.0);
  EXPECT_GE(plant->facilities.size(), 600u);
  EXPECT_GE(plant->landmarks.size(), 12u);
  EXPECT_LE(plant->landmarks.size(), 20u);
  ASSERT_EQ(plant->cameras.size(), 6u);
  int stations = 0;
  for (const auto& f : plant->facilities) stations += static_cast<int>(f.stations.size());
  EXPECT_GE(stations, 10);
  // Within the benchmark's landmark reach (28 m horizontally): CAM5 reaches two,
  // every other camera at least three, and some landmarks two cameras.
  std::map<std::string, int> reached;
  int shared = 0;
  for (const auto& l : plant->landmarks) {
    int by = 0;
    for (const auto& [id, pose] : plant->simulation->plant_from_camera_by_id) {
      EXPECT_GE(pose.translation.z(), 8.0);
      EXPECT_LE(pose.translation.z(), 10.0);
      if ((pose.translation.head<2>() - l.position.head<2>()).norm() <= 28.0) {
        ++reached[id];
        ++by;
      }
    }
    EXPECT_GE(by, 1) << l.id;
    shared += by >= 2 ? 1 : 0;
  }
  EXPECT_EQ(reached["CAM5"], 2);
  for (const auto& [id, n] : reached) {
    if (id != "CAM5") {
      EXPECT_GE(n, 3) << id;
    }
  }
  EXPECT_GE(shared, 2);
}

}  // namespace
}  // namespace plantshadow
