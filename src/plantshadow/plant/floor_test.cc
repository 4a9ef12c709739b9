#include "plantshadow/plant/floor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "plantshadow/core/units.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/testing/plant_test_util.h"

namespace plantshadow {
namespace {

using ::testing::HasSubstr;
using plant_test::ReplaceOnce;

TEST(Floor, Din18202Table3Limits) {
  using T = FloorTolerance;
  EXPECT_DOUBLE_EQ(FlatnessLimit(T::kDin18202Row3, 1.0), 0.004);
  EXPECT_DOUBLE_EQ(FlatnessLimit(T::kDin18202Row3, 4.0), 0.010);
  EXPECT_DOUBLE_EQ(FlatnessLimit(T::kDin18202Row3, 10.0), 0.012);
  EXPECT_DOUBLE_EQ(FlatnessLimit(T::kDin18202Row3, 15.0), 0.015);
  EXPECT_DOUBLE_EQ(FlatnessLimit(T::kDin18202Row3, 40.0), 0.015);  // the 15 m value beyond
  EXPECT_NEAR(FlatnessLimit(T::kDin18202Row3, 2.5), 0.007, 1e-12);   // linear between 1 and 4 m
  EXPECT_DOUBLE_EQ(FlatnessLimit(T::kDin18202Row4, 1.0), 0.003);
  EXPECT_DOUBLE_EQ(FlatnessLimit(T::kDin18202Row4, 4.0), 0.009);
  EXPECT_DOUBLE_EQ(FlatnessLimit(T::kFlat, 4.0), 0.0);
  for (FloorTolerance t : {T::kFlat, T::kDin18202Row3, T::kDin18202Row4})
    EXPECT_EQ(ParseFloorTolerance(ToString(t)), t);
  EXPECT_FALSE(ParseFloorTolerance("row3").has_value());
}

// The worst Stichmaß of `field` over fresh random chords of length d (not the generator's own).
double WorstChord(const FloorField& field, double d, double length, double width, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int c = 0; c < 1500; ++c) {
    const double x = length * u(rng), y = width * u(rng), phi = 2 * kPi * u(rng);
    const double x1 = x + d * std::cos(phi), y1 = y + d * std::sin(phi);
    if (x1 < 0 || x1 > length || y1 < 0 || y1 > width) continue;
    const double ha = field.HeightAt(x, y), hb = field.HeightAt(x1, y1);
    for (int k = 1; k < 10; ++k) {
      const double t = k / 10.0;
      worst = std::max(worst, std::abs(field.HeightAt(x + t * (x1 - x), y + t * (y1 - y)) - ((1 - t) * ha + t * hb)));
    }
  }
  return worst;
}

TEST(Floor, SeededFieldStaysWithinItsRowAndUsesMostOfIt) {
  const double length = 25.0, width = 18.0;
  for (FloorTolerance row : {FloorTolerance::kDin18202Row3, FloorTolerance::kDin18202Row4}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      const FloorField f = FloorField::Make({row, seed, 0.85}, length, width);
      double worst_ratio = 0.0;
      for (double d : {1.0, 4.0, 10.0, 15.0})
        worst_ratio = std::max(worst_ratio, WorstChord(f, d, length, width, seed + 100) / FlatnessLimit(row, d));
      EXPECT_LE(worst_ratio, 1.0) << ToString(row) << " seed " << seed;
      EXPECT_GE(worst_ratio, 0.6) << ToString(row) << " seed " << seed << ": the field should be a real floor";
      double lo = 1, hi = -1, sum = 0;
      int n = 0;
      for (double x = 0.25; x < length; x += 0.5)
        for (double y = 0.25; y < width; y += 0.5, ++n) {
          const double h = f.HeightAt(x, y);
          lo = std::min(lo, h);
          hi = std::max(hi, h);
          sum += h;
        }
      EXPECT_NEAR(sum / n, 0.0, 1e-9);
      EXPECT_LT(lo, -0.002);  // below the nominal level somewhere
      EXPECT_GT(hi, 0.002);
      EXPECT_EQ(f.HeightAt(3.3, 4.4), FloorField::Make({row, seed, 0.85}, length, width).HeightAt(3.3, 4.4));
    }
  }
  EXPECT_NE(FloorField::Make({FloorTolerance::kDin18202Row3, 1, 0.9}, length, width).HeightAt(5, 5),
            FloorField::Make({FloorTolerance::kDin18202Row3, 2, 0.9}, length, width).HeightAt(5, 5));
  EXPECT_EQ(FloorField::Make({FloorTolerance::kFlat, 1, 0.9}, length, width).HeightAt(5, 5), 0.0);
}

TEST(Floor, PriorFromToleranceGridAndPoints) {
  FloorKnowledge k;
  EXPECT_EQ(k.PriorAt(3, 4).height, 0.0);
  EXPECT_DOUBLE_EQ(k.PriorAt(3, 4).sigma, 0.0075);  // half the 15 m limit of row 3
  k.sigma = 0.004;
  EXPECT_DOUBLE_EQ(k.PriorAt(3, 4).sigma, 0.004);
  k.sigma.reset();

  FloorGrid g{1.0, 2.0, 2.0, 3, 2, {0.000, 0.004, 0.008, -0.002, 0.002, 0.010}};
  k.survey_grid = g;
  k.survey_sigma = 0.001;
  EXPECT_NEAR(k.PriorAt(3.0, 2.0).height, 0.004, 1e-12);            // a node
  EXPECT_NEAR(k.PriorAt(2.0, 3.0).height, 0.001, 1e-12);            // the middle of the first cell
  EXPECT_NEAR(k.PriorAt(6.0, 4.0).height, 0.010, 1e-12);            // the last node
  EXPECT_NEAR(k.PriorAt(9.0, 4.0).height, 0.010, 1e-12);            // clamped beyond it
  const double s_in = std::hypot(0.001, 0.5 * FlatnessLimit(FloorTolerance::kDin18202Row3, 2.0));
  EXPECT_NEAR(k.PriorAt(2.0, 3.0).sigma, s_in, 1e-12);
  EXPECT_GT(k.PriorAt(9.0, 4.0).sigma, s_in);                       // grows outside the grid

  FloorKnowledge pts;
  pts.survey_points = {{0, 0, 0.002}, {4, 0, 0.006}};
  EXPECT_NEAR(pts.PriorAt(0, 0).height, 0.002, 1e-12);
  EXPECT_NEAR(pts.PriorAt(2, 0).height, 0.004, 1e-12);  // equal weights half-way
  EXPECT_LT(pts.PriorAt(0.1, 0).sigma, pts.PriorAt(2, 0).sigma);
}

constexpr const char* kPlant = R"(name: P
hall: {length: 20, width: 10, height: 6}
floor:
  tolerance: din18202-row3
markers: {family: tagStandard52h13, size: 0.1, edge: outer}
landmarks:
  - {id: L1, tag_id: 0, x: 0, y: 2, z: 3, facing: wall, normal_yaw_deg: 0}
facilities:
  - id: T1
    kind: table
    tag_id: 10
    marker: {x: 0.2, y: 0, z: 0.9, yaw_deg: 0}
    box: {size: [1.6, 0.8, 0.9]}
simulation:
  camera: {x: 10, y: 3, z: 5, roll_deg: 180, pitch_deg: 0, yaw_deg: 30}
  facilities:
    T1: {x: 5, y: 5, z: -0.007, yaw_deg: 90}
)";

std::string Error(const std::string& text) {
  auto plant = ParsePlantYaml(text, "f.yaml");
  return plant.ok() ? "(parsed without error)" : plant.error().message;
}

TEST(FloorFile, KnowledgeAndTruthParseAndRoundTrip) {
  std::string text = ReplaceOnce(kPlant, "  tolerance: din18202-row3\n",
                                 "  tolerance: din18202-row4\n  survey:\n    sigma: 0.001\n    grid:\n"
                                 "      {x0: 0, y0: 0, spacing: 2, heights: [[0, 0.002, 0.004], [0.001, -0.003, 0]]}\n");
  text = ReplaceOnce(text, "box: {size: [1.6, 0.8, 0.9]}",
                     "box: {size: [1.6, 0.8, 0.9]}\n    base_height: 0.1\n    mounting_sigma: {position: 0.003, yaw_deg: 0.5}");
  text = ReplaceOnce(text, "edge: outer}", "edge: outer, print_scale_sigma: 0.001}");
  text += "  floor: {tolerance: din18202-row3, seed: 4, fill: 0.8}\n  print_scale: {batch: 0.005, per_tag_sigma: 0.0005}\n"
          "  marker_tilt:\n    T1: {roll_deg: 0.3, pitch_deg: -0.5}\n";
  auto plant = ParsePlantYaml(text, "f.yaml");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  EXPECT_EQ(plant->floor.tolerance, FloorTolerance::kDin18202Row4);
  ASSERT_TRUE(plant->floor.survey_grid.has_value());
  EXPECT_EQ(plant->floor.survey_grid->nx, 3);
  EXPECT_EQ(plant->floor.survey_grid->ny, 2);
  EXPECT_DOUBLE_EQ(plant->floor.survey_grid->heights[4], -0.003);
  EXPECT_DOUBLE_EQ(plant->facilities[0].base_height, 0.1);
  EXPECT_DOUBLE_EQ(plant->facilities[0].mounting_sigma_position, 0.003);
  EXPECT_NEAR(plant->facilities[0].mounting_sigma_yaw, DegToRad(0.5), 1e-15);
  EXPECT_DOUBLE_EQ(plant->markers.print_scale_sigma, 0.001);
  const SimulationSpec& sim = *plant->simulation;
  EXPECT_EQ(sim.floor.tolerance, FloorTolerance::kDin18202Row3);
  EXPECT_EQ(sim.floor.seed, 4u);
  EXPECT_DOUBLE_EQ(sim.print_scale.batch, 0.005);
  EXPECT_NEAR(sim.marker_tilt.at("T1").y(), DegToRad(-0.5), 1e-15);
  EXPECT_DOUBLE_EQ(sim.plant_from_facility.at("T1").position.z(), -0.007);

  auto again = ParsePlantYaml(ToPlantYaml(*plant), "again.yaml");
  ASSERT_TRUE(again.ok()) << again.error().ToString() << "\n" << ToPlantYaml(*plant);
  EXPECT_EQ(again->floor.survey_grid->heights, plant->floor.survey_grid->heights);
  EXPECT_EQ(again->floor.survey_sigma, 0.001);
  EXPECT_EQ(again->facilities[0].base_height, 0.1);
  EXPECT_EQ(again->facilities[0].mounting_sigma_position, 0.003);
  EXPECT_EQ(again->simulation->floor.fill, 0.8);
  EXPECT_EQ(again->simulation->print_scale.per_tag_sigma, 0.0005);
  EXPECT_EQ(again->simulation->marker_tilt.at("T1"), sim.marker_tilt.at("T1"));

  std::string points = ReplaceOnce(kPlant, "  tolerance: din18202-row3\n",
                                   "  sigma: 0.006\n  survey:\n    points:\n      - {x: 1, y: 1, z: 0.003}\n"
                                   "      - {x: 5, y: 1, z: -0.002}\n");
  auto p2 = ParsePlantYaml(points, "p.yaml");
  ASSERT_TRUE(p2.ok()) << p2.error().ToString();
  EXPECT_EQ(p2->floor.survey_points.size(), 2u);
  EXPECT_EQ(p2->floor.sigma, 0.006);
  auto p3 = ParsePlantYaml(ToPlantYaml(*p2), "p3.yaml");
  ASSERT_TRUE(p3.ok()) << p3.error().ToString();
  EXPECT_EQ(p3->floor.survey_points, p2->floor.survey_points);
}

TEST(FloorFile, BadInputNamesFileLineAndField) {
  const std::string grid_head = "  tolerance: din18202-row3\n  survey:\n    grid:\n      x0: 0\n      y0: 0\n      spacing: 2\n";
  const struct {
    std::string from, to, expected;
  } cases[] = {
      {"  tolerance: din18202-row3\n", "  sigma: -0.001\n", "f.yaml:4: floor.sigma: expected a length >= 0 in metres, got -0.001"},
      {"  tolerance: din18202-row3\n", "  tolerance: din18202-row3\n  sigma: 0.004\n", "floor.sigma: expected exactly one of tolerance"},
      {"  tolerance: din18202-row3\n", "  tolerance: row3\n", "f.yaml:4: floor.tolerance: expected one of flat, din18202-row3, din18202-row4"},
      {"  tolerance: din18202-row3\n", grid_head + "      heights: [[0, 0, 0], [0, 0]]\n",
       "f.yaml:10: floor.survey.grid.heights[1]: expected 3 heights like row 0 (a grid has no holes), got 2"},
      {"  tolerance: din18202-row3\n", grid_head + "      heights: [[0, 0, 0], [0, ~, 0]]\n",
       "floor.survey.grid.heights[1][1]: expected a number in metres"},
      {"  tolerance: din18202-row3\n", grid_head + "      heights: [[0, 0.2, 0], [0, 0, 0]]\n",
       "floor.survey.grid.heights[0][1]: expected a floor height within +-0.03 m of z = 0 (the floor's tolerance), got 0.2"},
      {"  tolerance: din18202-row3\n", grid_head + "      heights: [[0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]]\n",
       "floor.survey.grid (last node): expected a point inside the hall"},
      {"  tolerance: din18202-row3\n",
       "  tolerance: din18202-row3\n  survey:\n    points:\n      - {x: 1, y: 1, z: 0}\n      - {x: 1.0005, y: 1, z: 0.001}\n",
       "f.yaml:8: floor.survey.points[1]: duplicate point: points[0] is within 1 mm of it"},
      {"  tolerance: din18202-row3\n", "  tolerance: din18202-row3\n  survey:\n    points:\n      - {x: 1, y: 1, z: 0}\n    grid: {}\n",
       "floor.survey.grid: expected exactly one of points"},
      {"box: {size: [1.6, 0.8, 0.9]}", "box: {size: [1.6, 0.8, 0.9]}\n    mounting_sigma: {position: -0.002, yaw_deg: 0.2}",
       "f.yaml:14: facilities[0].mounting_sigma.position: expected a length >= 0 in metres, got -0.002"},
      {"box: {size: [1.6, 0.8, 0.9]}", "box: {size: [1.6, 0.8, 0.9]}\n    base_height: 0.1 m", "facilities[0].base_height: expected a number in metres"},
      {"    T1: {x: 5, y: 5, z: -0.007, yaw_deg: 90}\n",
       "    T1: {x: 5, y: 5, z: -0.007, yaw_deg: 90}\n  marker_tilt:\n    T1: {roll_deg: 0.6}\n",
       "f.yaml:19: simulation.marker_tilt.T1.roll_deg: expected a small tilt within +-0.5 degrees, got 0.6"},
      {"    T1: {x: 5, y: 5, z: -0.007, yaw_deg: 90}\n",
       "    T1: {x: 5, y: 5, z: -0.007, yaw_deg: 90}\n  marker_tilt:\n    T9: {roll_deg: 0.1}\n",
       "simulation.marker_tilt.T9: no facility has the id \"T9\""},
      {"    T1: {x: 5, y: 5, z: -0.007, yaw_deg: 90}\n",
       "    T1: {x: 5, y: 5, z: -0.007, yaw_deg: 90}\n  print_scale: {batch: 0.2}\n",
       "simulation.print_scale.batch: expected a relative scale error within +-0.05, got 0.2"},
      {"    T1: {x: 5, y: 5, z: -0.007, yaw_deg: 90}\n",
       "    T1: {x: 5, y: 5, z: -0.007, yaw_deg: 90}\n  floor: {tolerance: din18202-row3, fill: 1.5}\n",
       "simulation.floor.fill: expected a fraction of the limit in (0, 1], got 1.5"},
  };
  for (const auto& c : cases) EXPECT_THAT(Error(ReplaceOnce(kPlant, c.from, c.to)), HasSubstr(c.expected)) << c.to;
}

TEST(FloorFile, AFacilityBelowTheNominalFloorPassesTheSceneCheckWithinTheTolerance) {
  auto plant = ParsePlantYaml(kPlant, "f.yaml");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  EXPECT_TRUE(ValidateScene(*plant).ok()) << ValidateScene(*plant).error().ToString();  // z -7 mm, row 3
  auto deep = ParsePlantYaml(ReplaceOnce(kPlant, "z: -0.007", "z: -0.05"), "f.yaml");
  ASSERT_TRUE(deep.ok());
  const Status s = ValidateScene(*deep);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("facilities[0] (T1): the facility origin (5, 5, -0.05) m is outside the hall"));
  auto flat = ParsePlantYaml(ReplaceOnce(kPlant, "tolerance: din18202-row3", "tolerance: flat"), "f.yaml");
  ASSERT_TRUE(flat.ok());
  EXPECT_FALSE(ValidateScene(*flat).ok());  // a flat floor has no room below z = 0
}

}  // namespace
}  // namespace plantshadow
