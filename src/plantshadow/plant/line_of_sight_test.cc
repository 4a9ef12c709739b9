#include "plantshadow/plant/line_of_sight.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

// A 20 x 10 x 6 m hall, column C1 at (10, 5), a 2 x 1 x 2 m shelf S1 at (5, 5)
// turned by 90 deg (so 1 m along x, 2 m along y), and a table T1 without an
// expected pose.
Plant TestPlant() {
  Plant plant;
  plant.hall.length = 20;
  plant.hall.width = 10;
  plant.hall.height = 6;
  plant.hall.columns.push_back({"C1", {10.0, 5.0}, {0.4, 0.4}});
  Facility shelf;
  shelf.id = "S1";
  shelf.name = "Shelf 1";
  shelf.shape.size = {2.0, 1.0, 2.0};
  shelf.expected_plant_from_facility = PlanarPose{{5.0, 5.0, 0.0}, 3.14159265358979323846 / 2};
  plant.facilities.push_back(shelf);
  Facility table;
  table.id = "T1";
  table.shape.size = {3.0, 3.0, 1.0};
  plant.facilities.push_back(table);
  return plant;
}

TEST(BlockerOfSight, NamesTheColumnOrBoxInTheWayAndNothingElse) {
  const Plant plant = TestPlant();
  const Eigen::Vector3d eye(15.0, 8.0, 5.0);
  // Straight through the column at the height of a floor mark.
  EXPECT_EQ(BlockerOfSight(plant, {15.0, 5.0, 1.0}, {2.0, 5.0, 1.0}).value_or("clear"), "column C1");
  // From above, beside the column: the shelf (x in [4.5, 5.5], y in [4, 6],
  // up to 2 m) is met; a mark beside it is clear.
  EXPECT_EQ(BlockerOfSight(plant, eye, {4.0, 5.5, 0.5}).value_or("clear"), "facility S1 (Shelf 1)");
  EXPECT_FALSE(BlockerOfSight(plant, eye, {4.0, 8.5, 0.5}).has_value());
  // Passing just above the shelf's top (2 m) is clear, just below is not.
  EXPECT_FALSE(BlockerOfSight(plant, {5.0, 5.0, 5.0}, {5.0, 5.0, 2.05}).has_value());
  EXPECT_TRUE(BlockerOfSight(plant, {5.0, 5.0, 5.0}, {5.0, 5.0, 1.9}).has_value());
  // The facility the tag is fixed to does not hide its own mark on its top.
  EXPECT_FALSE(BlockerOfSight(plant, {5.0, 5.0, 5.0}, {5.0, 5.0, 2.0}, &plant.facilities[0]).has_value());
  // A facility without an expected pose is not known to block.
  EXPECT_FALSE(BlockerOfSight(plant, {0.5, 0.5, 5.0}, {0.5, 0.5, 0.1}).has_value());
}

TEST(BlockerOfSight, ReportsTheBlockerNearestTheEye) {
  const Plant plant = TestPlant();
  // From x = 12 toward x = 2 at 1 m: the column (x 9.8..10.2) comes before the shelf.
  EXPECT_EQ(BlockerOfSight(plant, {12.0, 5.0, 1.0}, {2.0, 5.0, 1.0}).value_or("clear"), "column C1");
  // From x = 0 toward x = 12: the shelf first.
  EXPECT_EQ(BlockerOfSight(plant, {0.0, 5.0, 1.0}, {12.0, 5.0, 1.0}).value_or("clear"),
            "facility S1 (Shelf 1)");
}

}  // namespace
}  // namespace plantshadow
