#include "plantshadow/plant/hall_truth.h"

#include <gtest/gtest.h>

#include <cmath>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

Plant TwoFacilities() {
  Plant p;
  p.hall = {25.0, 18.0, 6.0, {}};
  Facility a;
  a.id = "A";
  a.tag_id = 1;
  a.facility_from_marker = PlanarPose{Eigen::Vector3d(0.5, 0.0, 1.0), 0.0};
  Facility b = a;
  b.id = "B";
  b.tag_id = 2;
  p.facilities = {a, b};
  SimulationSpec sim;
  sim.seed = 9;
  sim.plant_from_facility["A"] = PlanarPose{Eigen::Vector3d(5.0, 4.0, 0.0), 0.3};
  sim.plant_from_facility["B"] = PlanarPose{Eigen::Vector3d(20.0, 14.0, 0.1), -1.0};  // on a 100 mm plinth
  sim.floor = {FloorTolerance::kDin18202Row3, 3, 0.9};
  sim.marker_tilt["B"] = Eigen::Vector2d(DegToRad(0.5), DegToRad(-0.3));
  p.simulation = sim;
  return p;
}

TEST(HallTruth, FacilitiesStandOnTheFloorPlusTheirBase) {
  const Plant plant = TwoFacilities();
  const HallTruth truth(plant);
  const PlanarPose a = *truth.PlantFromFacility("A");
  const PlanarPose b = *truth.PlantFromFacility("B");
  EXPECT_DOUBLE_EQ(a.position.z(), truth.FloorHeight(5.0, 4.0));
  EXPECT_DOUBLE_EQ(b.position.z(), 0.1 + truth.FloorHeight(20.0, 14.0));
  EXPECT_NE(truth.FloorHeight(5.0, 4.0), 0.0);
  EXPECT_EQ(a.position.head<2>(), Eigen::Vector2d(5.0, 4.0));  // the floor moves z only
  EXPECT_EQ(a.yaw, 0.3);
  EXPECT_FALSE(truth.PlantFromFacility("C").has_value());
}

TEST(HallTruth, ATiltedMarkKeepsItsCentreAndTiltsItsNormal) {
  const Plant plant = TwoFacilities();
  const HallTruth truth(plant);
  const Rigid3d level = (*truth.PlantFromFacility("B") * plant.facilities[1].facility_from_marker).ToRigid();
  const Rigid3d tilted = truth.PlantFromMarker(plant.facilities[1]);
  EXPECT_LT((tilted.translation - level.translation).norm(), 1e-12);
  const double angle = std::acos(tilted.RotationMatrix().col(2).dot(Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(angle, std::hypot(DegToRad(0.5), DegToRad(0.3)), 1e-5);
  const Rigid3d a = truth.PlantFromMarker(plant.facilities[0]);
  EXPECT_NEAR(a.RotationMatrix().col(2).z(), 1.0, 1e-15);  // untilted
}

TEST(HallTruth, PrintScaleOfTheBatchAndOfEachTag) {
  Plant plant = TwoFacilities();
  plant.simulation->print_scale = {0.005, 0.0};
  EXPECT_DOUBLE_EQ(HallTruth(plant).TagScale(7), 1.005);
  plant.simulation->print_scale = {0.003, 0.0005};
  const HallTruth truth(plant);
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int id = 0; id < n; ++id) {
    const double e = truth.TagScale(id) - 1.003;
    sum += e;
    sum2 += e * e;
  }
  EXPECT_NEAR(sum / n, 0.0, 4.0 * 0.0005 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.0005, 0.00005);
  EXPECT_EQ(truth.TagScale(5), HallTruth(plant).TagScale(5));  // seeded
}

}  // namespace
}  // namespace plantshadow
