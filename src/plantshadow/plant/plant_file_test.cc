#include "plantshadow/plant/plant_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include <unistd.h>

#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/units.h"
#include "plantshadow/testing/plant_test_util.h"

namespace plantshadow {
namespace {

using ::testing::HasSubstr;
using plant_test::ReplaceOnce;

// Line numbers matter: the tests below name them.
constexpr const char* kBase = R"(name: Test plant
hall:
  name: H
  length: 20
  width: 10
  height: 6
  columns:
    - {id: C1, x: 10, y: 5, size: [0.4, 0.4]}
camera:
  uri: "sim:"
  approximate_position: {x: 10, y: 3, z: 5}
markers:
  family: tagStandard52h13
  size: 0.1
  edge: outer
landmarks:
  - {id: L1, tag_id: 0, x: 0, y: 2, z: 3, facing: wall, normal_yaw_deg: 0}
  - {id: L2, tag_id: 1, x: 20, y: 8, z: 3, facing: wall, normal_yaw_deg: 180}
  - {id: L3, tag_id: 2, x: 5, y: 0, z: 2.5, facing: wall, normal_yaw_deg: 90}
facilities:
  - id: T1
    kind: table
    tag_id: 10
    marker: {x: 0.2, y: 0, z: 0.9, yaw_deg: 0}
    box: {size: [1.6, 0.8, 0.9]}
    expected_pose: {x: 5, y: 5, yaw_deg: 90}
  - id: T2
    kind: table
    tag_id: 11
    marker: {x: 0, y: 0, z: 1.0, yaw_deg: 0}
    box: {size: [1, 1, 1], origin: [0, 0, 0]}
    stations:
      - {id: S1, kind: source, x: 0, y: -1, yaw_deg: 90}
simulation:
  seed: 3
  camera: {x: 10, y: 3, z: 5, roll_deg: 180, pitch_deg: 0, yaw_deg: 30}
  facilities:
    T1: {x: 5, y: 5, yaw_deg: 90}
    T2: {x: 15, y: 5, yaw_deg: 0}
)";

// The parse error of `text`, or a failure.
std::string ParseError(const std::string& text) {
  auto plant = ParsePlantYaml(text, "t.yaml");
  if (plant.ok()) return "(parsed without error)";
  EXPECT_EQ(plant.error().code, ErrorCode::kParse);
  return plant.error().message;
}

TEST(PlantFile, BaseParsesWithValuesInSiUnits) {
  auto plant = ParsePlantYaml(kBase, "t.yaml");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  EXPECT_EQ(plant->name, "Test plant");
  EXPECT_EQ(plant->source_path, "t.yaml");
  EXPECT_EQ(plant->hall.length, 20.0);
  ASSERT_EQ(plant->hall.columns.size(), 1u);
  EXPECT_EQ(plant->hall.columns[0].size, Eigen::Vector2d(0.4, 0.4));
  ASSERT_EQ(plant->landmarks.size(), 3u);
  // A wall tag facing +x: +z_T = (1,0,0), +y_T = plant up, +x_T = (0,1,0).
  EXPECT_TRUE(plant->landmarks[0].plant_from_tag_rotation.isApprox(
      (Eigen::Matrix3d() << 0, 0, 1, 1, 0, 0, 0, 1, 0).finished(), 1e-15));
  EXPECT_EQ(plant->landmarks[0].survey_sigma, 0.005);  // default
  ASSERT_EQ(plant->facilities.size(), 2u);
  const Facility& t1 = plant->facilities[0];
  EXPECT_EQ(t1.name, "T1");  // defaults to the id
  EXPECT_EQ(t1.shape.kind, Shape::Kind::kBox);
  EXPECT_EQ(t1.shape.size, Eigen::Vector3d(1.6, 0.8, 0.9));
  EXPECT_EQ(t1.shape.origin, Eigen::Vector3d::Zero());
  ASSERT_TRUE(t1.expected_plant_from_facility.has_value());
  EXPECT_DOUBLE_EQ(t1.expected_plant_from_facility->yaw, kPi / 2);
  EXPECT_EQ(plant->facilities[1].stations.at(0).facility_from_station.yaw, DegToRad(90));
  ASSERT_TRUE(plant->simulation.has_value());
  EXPECT_EQ(plant->simulation->seed, 3u);
  // roll 180: C's +z points down; yaw 30: C's +x (pan 0) at 30 deg in the plant.
  const Eigen::Matrix3d r = plant->simulation->plant_from_camera.RotationMatrix();
  EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d(std::cos(DegToRad(30)), std::sin(DegToRad(30)), 0), 1e-12));
  EXPECT_EQ(plant->simulation->mechanics.tilt_error_slope, 0.0132);  // default
  EXPECT_EQ(plant->simulation->plant_from_facility.at("T2").position, Eigen::Vector3d(15, 5, 0));
  EXPECT_TRUE(ValidateScene(*plant).ok()) << ValidateScene(*plant).error().ToString();
}

struct BadCase {
  const char* from;
  const char* to;
  const char* message;  // expected substring: file:line: path: what
};

TEST(PlantFile, EveryRuleRefusesWithFileLineAndField) {
  const BadCase cases[] = {
      {"yaw_deg: 0}\n    box: {size: [1.6", "yaw_deg: 90 deg}\n    box: {size: [1.6",
       "t.yaml:24: facilities[0].marker.yaw_deg: expected a number in degrees, got \"90 deg\""},
      {"length: 20", "length: 20 m", "t.yaml:4: hall.length: expected a number in metres, got \"20 m\""},
      {"length: 20", "length: [20]", "t.yaml:4: hall.length: expected a number in metres, got a list"},
      {"length: 20", "length: \"20\"", "t.yaml:4: hall.length: expected a number in metres, got the quoted text \"20\""},
      {"length: 20", "length: -20", "t.yaml:4: hall.length: expected a positive length in metres, got -20"},
      {"length: 20", "length: 0", "t.yaml:4: hall.length: expected a positive length in metres, got 0"},
      {"    kind: table\n    tag_id: 10", "    kind: table\n    colour: red\n    tag_id: 10",
       "t.yaml:23: facilities[0].colour: unknown key (expected one of"},
      {"name: Test plant\n", "name: Test plant\ncolour: red\n", "t.yaml:2: colour: unknown key"},
      {"    kind: table\n    tag_id: 10\n", "    tag_id: 10\n", "t.yaml:21: facilities[0].kind: missing, expected text"},
      {"markers:\n  family: tagStandard52h13\n  size: 0.1\n  edge: outer\n", "", "t.yaml:1: markers: missing"},
      {"  edge: outer\n", "", "t.yaml:12: markers.edge: missing, expected one of outer, border"},
      {"  edge: outer", "  edge: inner", "t.yaml:15: markers.edge: expected one of outer, border, got \"inner\""},
      {"[1.6, 0.8, 0.9]", "[1.6, -0.8, 0.9]",
       "t.yaml:25: facilities[0].box.size[1]: expected a positive length in metres, got -0.8"},
      {"[1.6, 0.8, 0.9]", "[1.6, 0.8]", "t.yaml:25: facilities[0].box.size: expected a list of 3 numbers in metres"},
      {"x: 0, y: 2, z: 3,", "x: 0, y: 2, z: .nan,", "t.yaml:17: landmarks[0].z: expected a number in metres, got \".nan\""},
      {"x: 0, y: 2, z: 3,", "x: 0, y: 2, z: nan,", "t.yaml:17: landmarks[0].z: expected a number in metres (finite), got \"nan\""},
      {"x: 0, y: 2, z: 3,", "x: 0, y: 2, z: 1e999,", "t.yaml:17: landmarks[0].z: expected a number in metres"},
      {"{id: L2,", "{id: L1,", "t.yaml:18: landmarks[1].id: duplicate landmark id \"L1\""},
      {"  - id: T2\n", "  - id: T1\n", "t.yaml:27: facilities[1].id: duplicate facility id \"T1\""},
      {"tag_id: 10", "tag_id: 2", "t.yaml:23: facilities[0].tag_id: tag id 2 is already used by landmark \"L3\""},
      {"tag_id: 1,", "tag_id: 0,", "t.yaml:18: landmarks[1].tag_id: tag id 0 is already used by landmark \"L1\""},
      {"tag_id: 11", "tag_id: 10", "t.yaml:29: facilities[1].tag_id: tag id 10 is already used by facility \"T1\""},
      {"tag_id: 10", "tag_id: 48714", "t.yaml:23: facilities[0].tag_id: expected a tag id from 0 to 48713"},
      {"tag_id: 10", "tag_id: 1.5", "t.yaml:23: facilities[0].tag_id: expected an integer, got \"1.5\""},
      {"family: tagStandard52h13", "family: tag36h10",
       "t.yaml:13: markers.family: expected one of tag16h5, tag25h9, tag36h11, tagCircle21h7, tagCircle49h12, "
       "tagCustom48h12, tagStandard41h12, tagStandard52h13, got \"tag36h10\""},
      {"    T2: {x: 15, y: 5, yaw_deg: 0}\n", "",
       "t.yaml:37: simulation.facilities: missing the true pose of facility \"T2\" (facilities[1])"},
      {"    T2: {x: 15, y: 5, yaw_deg: 0}\n", "    T2: {x: 15, y: 5, yaw_deg: 0}\n    T9: {x: 1, y: 1, yaw_deg: 0}\n",
       "t.yaml:40: simulation.facilities.T9: no facility has the id \"T9\""},
      {"    T2: {x: 15, y: 5, yaw_deg: 0}\n", "    T2: {x: 15, y: 5, yaw_deg: 0}\n  landmarks:\n    L7: {x: 1, y: 1, z: 1}\n",
       "t.yaml:41: simulation.landmarks.L7: no landmark has the id \"L7\""},
      {"  camera: {x: 10, y: 3, z: 5, roll_deg: 180, pitch_deg: 0, yaw_deg: 30}\n", "",
       "t.yaml:34: simulation.camera: missing"},
      {"  width: 10\n", "  width: 10\n  width: 11\n", "t.yaml:6: hall.width: duplicate key"},
      {"{id: S1, kind: source", "{id: S1, kind: sink", "t.yaml:33: facilities[1].stations[0].kind: expected one of source, target, both"},
      {"box: {size: [1, 1, 1], origin: [0, 0, 0]}", "marker2: 1",
       "t.yaml:27: facilities[1]: missing shape, expected box"},
      {"box: {size: [1, 1, 1], origin: [0, 0, 0]}", "box: {size: [1, 1, 1]}\n    model: {file: m.glb}",
       "t.yaml:27: facilities[1]: expected either box or model, got both"},
      {"uri: \"sim:\"", "uri: \"vapix://root:secret@10.0.0.5\"", "t.yaml:10: camera.uri: a password does not belong in the plant file"},
      {"uri: \"sim:\"", "uri: \"http://cam\"", "t.yaml:10: camera.uri: expected \"sim:\", \"vapix://user@host[:port]\""},
      {"uri: \"sim:\"", "uri: \"onvif://user@\"", "t.yaml:10: camera.uri: expected onvif://user@host[:port], got no host"},
      {"facing: wall, normal_yaw_deg: 0}", "facing: sideways}", "t.yaml:17: landmarks[0].facing: expected one of up, down, wall, custom"},
      {"facing: wall, normal_yaw_deg: 0}", "facing: wall}", "t.yaml:17: landmarks[0].normal_yaw_deg: missing"},
      {"  seed: 3\n", "  seed: 3\n  mechanics: {settle_time_s: -1}\n",
       "t.yaml:36: simulation.mechanics.settle_time_s: expected a number >= 0 in seconds, got -1"},
      {"  seed: 3\n", "  seed: 3\n  mechanics: {backlash: 1}\n", "t.yaml:36: simulation.mechanics.backlash: unknown key"},
      {"  seed: 3\n", "  seed: 3\n  imaging: {jpeg_quality: 101}\n",
       "t.yaml:36: simulation.imaging.jpeg_quality: expected an integer from 1 to 100, got 101"},
      {"  seed: 3\n", "  seed: 3\n  imaging: {response: sRGB}\n",
       "t.yaml:36: simulation.imaging.response: expected linear, srgb or gamma <g> with g from 0.2 to 5"},
      {"  seed: 3\n", "  seed: 3\n  imaging: {contrast: 0}\n",
       "t.yaml:36: simulation.imaging.contrast: expected a fraction > 0 and <= 1, got 0"},
      {"  seed: 3\n", "  seed: 3\n  mechanics: {rest_report_lead_s: -0.1}\n",
       "t.yaml:36: simulation.mechanics.rest_report_lead_s: expected a number >= 0 in seconds, got -0.1"},
      {"  seed: 3\n", "  seed: -3\n", "t.yaml:35: simulation.seed: expected an integer from 0 to 4294967295, got -3"},
      {"  columns:\n    - {id: C1, x: 10, y: 5, size: [0.4, 0.4]}\n", "  columns: 5\n", "t.yaml:7: hall.columns: expected a list"},
      // Issue 17: absurd sizes and coordinates once passed every check and reached the exports.
      {"  height: 6\n", "  height: 1.7e308\n", "t.yaml:6: hall.height: expected a number in metres within +-10000"},
      {"origin: [0, 0, 0]", "origin: [9.2e18, 0, 0]",
       "t.yaml:31: facilities[1].box.origin[0]: expected a number in metres within +-10000"},
      {"x: 0, y: 2, z: 3,", "x: -20000, y: 2, z: 3,", "t.yaml:17: landmarks[0].x: expected a number in metres within"},
      {"yaw_deg: 30}", "yaw_deg: 1e30}", "t.yaml:36: simulation.camera.yaw_deg: expected a number in degrees within +-360"},
      {"hall:\n", "hall: [1\n", "t.yaml:"},
      {"hall:\n  name: H\n", "hall:\n  name: [H\n", "not valid YAML"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string("replacing ") + c.from + " by " + c.to);
    EXPECT_THAT(ParseError(ReplaceOnce(kBase, c.from, c.to)), HasSubstr(c.message));
  }
}

// Damaged files never crash: every single-line deletion and every truncation
// either parses or gives a located parse error.
TEST(PlantFile, DamagedFilesGiveErrorsNotCrashes) {
  const std::string base = kBase;
  std::vector<size_t> starts = {0};
  for (size_t i = 0; i < base.size(); ++i)
    if (base[i] == '\n') starts.push_back(i + 1);
  int errors = 0;
  for (size_t k = 0; k + 1 < starts.size(); ++k) {
    const std::string deleted = base.substr(0, starts[k]) + base.substr(starts[k + 1]);
    const std::string truncated = base.substr(0, starts[k]) + base.substr(starts[k], (starts[k + 1] - starts[k]) / 2);
    for (const auto& text : {deleted, truncated}) {
      auto plant = ParsePlantYaml(text, "t.yaml");
      if (!plant.ok()) {
        ++errors;
        EXPECT_THAT(plant.error().message, ::testing::StartsWith("t.yaml")) << text;
      }
    }
  }
  EXPECT_GT(errors, 40);  // most damage is detected
}

TEST(PlantFile, EmptyAndNonMappingDocumentsAreRefused) {
  EXPECT_THAT(ParseError(""), HasSubstr("t.yaml: (document): expected a plant description, got an empty file"));
  EXPECT_THAT(ParseError("- 1\n- 2\n"), HasSubstr("t.yaml:1: : expected a mapping"));
}

TEST(PlantFile, LandmarkFacingForms) {
  auto with = [](const std::string& facing) {
    auto plant = ParsePlantYaml(ReplaceOnce(kBase, "facing: wall, normal_yaw_deg: 0}", facing + "}"), "t.yaml");
    EXPECT_TRUE(plant.ok()) << plant.error().ToString();
    return plant.ok() ? plant->landmarks[0].plant_from_tag_rotation : Eigen::Matrix3d::Zero().eval();
  };
  const Eigen::Matrix3d up = with("facing: up, yaw_deg: 90");
  EXPECT_TRUE(up.col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
  EXPECT_TRUE(up.col(0).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  const Eigen::Matrix3d down = with("facing: down");
  EXPECT_TRUE(down.col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-15));
  EXPECT_TRUE(down.col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-15));
  // A tag on a wall facing +y, tilted 30 deg up: normal (0, cos30, sin30), +y_T leans back.
  const Eigen::Matrix3d tilted = with("facing: wall, normal_yaw_deg: 90, tilt_deg: 30");
  EXPECT_TRUE(tilted.col(2).isApprox(Eigen::Vector3d(0, std::cos(kPi / 6), 0.5), 1e-15));
  EXPECT_TRUE(tilted.col(1).isApprox(Eigen::Vector3d(0, -0.5, std::cos(kPi / 6)), 1e-15));
  EXPECT_TRUE(tilted.col(0).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-15));  // reader's right on a +y-facing wall
  EXPECT_NEAR(tilted.determinant(), 1.0, 1e-15);
  const Eigen::Matrix3d custom = with("facing: custom, roll_deg: 10, pitch_deg: 20, yaw_deg: 30");
  EXPECT_TRUE(custom.isApprox(RotZ(DegToRad(30)) * RotY(DegToRad(20)) * RotX(DegToRad(10)), 1e-15));
}

TEST(PlantFile, RollPitchYawRoundTripsAwayFromAndAtGimbalLock) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> pitch(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d r = RotationFromRollPitchYaw(angle(rng), pitch(rng), angle(rng));
    const Eigen::Vector3d rpy = RollPitchYawFromRotation(r);
    EXPECT_LT((RotationFromRollPitchYaw(rpy[0], rpy[1], rpy[2]) - r).cwiseAbs().maxCoeff(), 1e-12);
  }
  const Eigen::Matrix3d locked = RotationFromRollPitchYaw(0.3, kPi / 2, -1.1);
  const Eigen::Vector3d rpy = RollPitchYawFromRotation(locked);
  EXPECT_LT((RotationFromRollPitchYaw(rpy[0], rpy[1], rpy[2]) - locked).cwiseAbs().maxCoeff(), 1e-12);
}

// A plant with every field away from its default.
Plant FullPlant() {
  Plant p;
  p.name = "Round trip: all fields";
  p.hall_name = "Hall 7";
  p.source_path = "x.yaml";
  p.hall.length = 31.123456789012345;
  p.hall.width = 17.1;
  p.hall.height = 7.3;
  p.hall.columns = {{"C1", {3.3, 4.4}, {0.45, 0.35}}, {"C 2", {20.1, 9.9}, {0.3, 0.3}}};
  p.camera.uri = "vapix://operator@192.168.0.90:8080";
  p.camera.profile = "profiles/m5525.yaml";
  p.camera.approximate_position = Eigen::Vector3d(15.5, 8.25, 6.9);
  p.markers = {"tag36h11", 0.16, TagSizeEdge::kBorder};
  auto landmark = [](std::string id, int tag, Eigen::Vector3d pos, Eigen::Matrix3d r) {
    Landmark l;
    l.id = std::move(id);
    l.tag_id = tag;
    l.position = pos;
    l.survey_sigma = 0.0021;
    l.plant_from_tag_rotation = r;
    return l;
  };
  p.landmarks = {
      landmark("up", 0, {1.0 / 3.0, 2.2, 0.0}, RotZ(0.7)),
      landmark("down", 1, {2.0, 3.0, 7.3}, RotZ(-2.1) * RotX(kPi)),
      landmark("wall", 2, {0.0, 5.5, 3.1}, WallTagRotation(0.1, 0.0)),
      landmark("tilted", 3, {31.0, 5.5, 3.1}, WallTagRotation(kPi - 0.05, 0.3)),
      landmark("odd", 4, {9.0, 0.0, 2.9}, RotationFromRollPitchYaw(0.4, -0.25, 1.3)),
  };
  Facility a;
  a.id = "A1";
  a.name = "Press: \"big\" one";
  a.kind = "press";
  a.tag_id = 100;
  a.facility_from_marker = {{0.123456789, -0.2, 2.6}, -0.77};
  a.shape.size = {1.8, 1.5, 2.6};
  a.shape.origin = {0.1, -0.05, 0.0};
  a.stations = {{"A1-in", "target", {{-1.2, 0.0, 0.0}, 0.5}}, {"A1-out", "both", {{1.2, 0.3, 0.05}, -2.9}}};
  a.expected_plant_from_facility = PlanarPose{{5.0, 6.0, 0.01}, 3.0};
  Facility b;
  b.id = "yes";  // a YAML 1.1 boolean word: must stay text
  b.name = "";
  b.kind = "shelf";
  b.tag_id = 101;
  b.facility_from_marker = {{0, 0, 2.0}, 0.0};
  b.shape.kind = Shape::Kind::kModel;
  b.shape.model_path = "models/shelf.glb";
  b.shape.units = 0.001;
  b.shape.up_axis = "y";
  Facility c = b;
  c.id = "C3";
  c.tag_id = 586;
  c.shape.units = 0.0417;
  p.facilities = {a, b, c};
  SimulationSpec sim;
  sim.seed = 4000000000u;
  sim.plant_from_camera = Rigid3d(RotationFromRollPitchYaw(DegToRad(179.3), DegToRad(0.6), DegToRad(-121.7)),
                                  Eigen::Vector3d(15.51, 8.2, 6.95));
  sim.plant_from_facility = {{"A1", {{5.01, 6.02, 0.0}, 3.05}}, {"yes", {{10, 2, 0}, -0.1}}, {"C3", {{12, 2, 0}, 1e-9}}};
  sim.landmark_true_position = {{"wall", {0.0, 5.52, 3.1}}};
  sim.mechanics.pan_backlash_deg = 0.05;
  sim.mechanics.tilt_error_slope = -0.01;
  sim.mechanics.tilt_error_offset_deg = 0.9;
  sim.mechanics.max_speed_deg_s = 120.5;
  sim.mechanics.stream_latency_s = 0.2;
  sim.imaging.width = 1280;
  sim.imaging.height = 720;
  sim.imaging.hfov_tele_deg = 5.5;
  sim.imaging.noise_sigma = 0.0;
  sim.imaging.jpeg_quality = 95;
  sim.imaging.response = "gamma 1.8";
  sim.imaging.exposure = 1.4;
  sim.imaging.contrast = 0.3;
  sim.imaging.exposure_time_s = 0.02;
  sim.imaging.autofocus_time_s = 0.7;
  sim.mechanics.rest_report_lead_s = 0.04;
  p.simulation = sim;
  return p;
}

void ExpectNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-12) << what << "\n" << a << "\nvs\n" << b;
}

void ExpectSamePlant(const Plant& a, const Plant& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.hall_name, b.hall_name);
  EXPECT_EQ(a.hall.length, b.hall.length);
  EXPECT_EQ(a.hall.width, b.hall.width);
  EXPECT_EQ(a.hall.height, b.hall.height);
  ASSERT_EQ(a.hall.columns.size(), b.hall.columns.size());
  for (size_t i = 0; i < a.hall.columns.size(); ++i) {
    EXPECT_EQ(a.hall.columns[i].id, b.hall.columns[i].id);
    EXPECT_EQ(a.hall.columns[i].centre, b.hall.columns[i].centre);
    EXPECT_EQ(a.hall.columns[i].size, b.hall.columns[i].size);
  }
  EXPECT_EQ(a.camera.uri, b.camera.uri);
  EXPECT_EQ(a.camera.profile, b.camera.profile);
  EXPECT_EQ(a.camera.approximate_position.has_value(), b.camera.approximate_position.has_value());
  if (a.camera.approximate_position && b.camera.approximate_position) {
    EXPECT_EQ(*a.camera.approximate_position, *b.camera.approximate_position);
  }
  EXPECT_EQ(a.markers.family, b.markers.family);
  EXPECT_EQ(a.markers.size, b.markers.size);
  EXPECT_EQ(a.markers.edge, b.markers.edge);
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (size_t i = 0; i < a.landmarks.size(); ++i) {
    EXPECT_EQ(a.landmarks[i].id, b.landmarks[i].id);
    EXPECT_EQ(a.landmarks[i].tag_id, b.landmarks[i].tag_id);
    EXPECT_EQ(a.landmarks[i].position, b.landmarks[i].position);
    EXPECT_EQ(a.landmarks[i].survey_sigma, b.landmarks[i].survey_sigma);
    ExpectNear(a.landmarks[i].plant_from_tag_rotation, b.landmarks[i].plant_from_tag_rotation, "landmark " + a.landmarks[i].id);
  }
  ASSERT_EQ(a.facilities.size(), b.facilities.size());
  for (size_t i = 0; i < a.facilities.size(); ++i) {
    const Facility& fa = a.facilities[i];
    const Facility& fb = b.facilities[i];
    EXPECT_EQ(fa.id, fb.id);
    EXPECT_EQ(fa.name, fb.name);
    EXPECT_EQ(fa.kind, fb.kind);
    EXPECT_EQ(fa.tag_id, fb.tag_id);
    EXPECT_EQ(fa.facility_from_marker.position, fb.facility_from_marker.position);
    EXPECT_NEAR(fa.facility_from_marker.yaw, fb.facility_from_marker.yaw, 1e-12);
    EXPECT_EQ(fa.shape.kind, fb.shape.kind);
    EXPECT_EQ(fa.shape.size, fb.shape.size);
    EXPECT_EQ(fa.shape.origin, fb.shape.origin);
    EXPECT_EQ(fa.shape.model_path, fb.shape.model_path);
    EXPECT_EQ(fa.shape.units, fb.shape.units);
    EXPECT_EQ(fa.shape.up_axis, fb.shape.up_axis);
    ASSERT_EQ(fa.stations.size(), fb.stations.size());
    for (size_t s = 0; s < fa.stations.size(); ++s) {
      EXPECT_EQ(fa.stations[s].id, fb.stations[s].id);
      EXPECT_EQ(fa.stations[s].kind, fb.stations[s].kind);
      EXPECT_EQ(fa.stations[s].facility_from_station.position, fb.stations[s].facility_from_station.position);
      EXPECT_NEAR(fa.stations[s].facility_from_station.yaw, fb.stations[s].facility_from_station.yaw, 1e-12);
    }
    ASSERT_EQ(fa.expected_plant_from_facility.has_value(), fb.expected_plant_from_facility.has_value());
    if (fa.expected_plant_from_facility) {
      EXPECT_EQ(fa.expected_plant_from_facility->position, fb.expected_plant_from_facility->position);
      EXPECT_NEAR(fa.expected_plant_from_facility->yaw, fb.expected_plant_from_facility->yaw, 1e-12);
    }
  }
  ASSERT_EQ(a.simulation.has_value(), b.simulation.has_value());
  if (!a.simulation) return;
  const SimulationSpec& sa = *a.simulation;
  const SimulationSpec& sb = *b.simulation;
  EXPECT_EQ(sa.seed, sb.seed);
  ExpectNear(sa.plant_from_camera.translation, sb.plant_from_camera.translation, "camera position");
  ExpectNear(sa.plant_from_camera.RotationMatrix(), sb.plant_from_camera.RotationMatrix(), "camera rotation");
  ASSERT_EQ(sa.plant_from_facility.size(), sb.plant_from_facility.size());
  for (const auto& [id, pose] : sa.plant_from_facility) {
    ASSERT_TRUE(sb.plant_from_facility.count(id)) << id;
    EXPECT_EQ(pose.position, sb.plant_from_facility.at(id).position);
    EXPECT_NEAR(pose.yaw, sb.plant_from_facility.at(id).yaw, 1e-12);
  }
  EXPECT_EQ(sa.landmark_true_position, sb.landmark_true_position);
  const MechanicsModel& ma = sa.mechanics;
  const MechanicsModel& mb = sb.mechanics;
  const double fa[] = {ma.pan_backlash_deg, ma.tilt_backlash_deg, ma.repeatability_at_full_speed_deg,
                       ma.repeatability_at_min_speed_deg, ma.tilt_error_slope, ma.tilt_error_offset_deg,
                       ma.tilt_axis_offset_deg, ma.pan_offset_deg, ma.readout_resolution_deg, ma.min_speed_deg_s,
                       ma.max_speed_deg_s, ma.acceleration_deg_s2, ma.settle_time_s, ma.zoom_travel_time_s,
                       ma.command_latency_s, ma.frame_rate_hz, ma.stream_latency_s, ma.rest_report_lead_s};
  const double fb[] = {mb.pan_backlash_deg, mb.tilt_backlash_deg, mb.repeatability_at_full_speed_deg,
                       mb.repeatability_at_min_speed_deg, mb.tilt_error_slope, mb.tilt_error_offset_deg,
                       mb.tilt_axis_offset_deg, mb.pan_offset_deg, mb.readout_resolution_deg, mb.min_speed_deg_s,
                       mb.max_speed_deg_s, mb.acceleration_deg_s2, mb.settle_time_s, mb.zoom_travel_time_s,
                       mb.command_latency_s, mb.frame_rate_hz, mb.stream_latency_s, mb.rest_report_lead_s};
  for (size_t i = 0; i < std::size(fa); ++i) EXPECT_EQ(fa[i], fb[i]) << "mechanics field " << i;
  const ImagingModel& ia = sa.imaging;
  const ImagingModel& ib = sb.imaging;
  EXPECT_EQ(ia.width, ib.width);
  EXPECT_EQ(ia.height, ib.height);
  EXPECT_EQ(ia.hfov_wide_deg, ib.hfov_wide_deg);
  EXPECT_EQ(ia.hfov_tele_deg, ib.hfov_tele_deg);
  EXPECT_EQ(ia.defocus_blur_px, ib.defocus_blur_px);
  EXPECT_EQ(ia.noise_sigma, ib.noise_sigma);
  EXPECT_EQ(ia.exposure_variation, ib.exposure_variation);
  EXPECT_EQ(ia.jpeg_quality, ib.jpeg_quality);
  EXPECT_EQ(ia.response, ib.response);
  EXPECT_EQ(ia.exposure, ib.exposure);
  EXPECT_EQ(ia.contrast, ib.contrast);
  EXPECT_EQ(ia.exposure_time_s, ib.exposure_time_s);
  EXPECT_EQ(ia.autofocus_time_s, ib.autofocus_time_s);
}

TEST(PlantFile, FullRoundTripKeepsEveryValue) {
  const Plant original = FullPlant();
  const std::string yaml = ToPlantYaml(original);
  auto parsed = ParsePlantYaml(yaml, "x.yaml");
  ASSERT_TRUE(parsed.ok()) << parsed.error().ToString() << "\n" << yaml;
  ExpectSamePlant(original, *parsed);
  // Each landmark orientation used its simplest form.
  EXPECT_THAT(yaml, HasSubstr("facing: up"));
  EXPECT_THAT(yaml, HasSubstr("facing: down"));
  EXPECT_THAT(yaml, HasSubstr("facing: wall"));
  EXPECT_THAT(yaml, HasSubstr("tilt_deg:"));
  EXPECT_THAT(yaml, HasSubstr("facing: custom"));
  EXPECT_THAT(yaml, HasSubstr("units: mm"));
}

TEST(PlantFile, SaveAndLoadThroughAFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("plantshadow_plant_file_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  Plant plant = FullPlant();
  const auto path = dir / "sub" / "plant.yaml";
  ASSERT_TRUE(SavePlantFile(path, plant).ok());
  // The model files do not exist yet: LoadPlantFile names the missing one.
  auto missing = LoadPlantFile(path);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_THAT(missing.error().message, HasSubstr("facilities[1] (yes).model.file: no such file"));
  ASSERT_TRUE(WriteFileAtomically(dir / "sub" / "models" / "shelf.glb", "glTF").ok());
  auto loaded = LoadPlantFile(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().ToString();
  EXPECT_EQ(loaded->source_path, path.string());
  ExpectSamePlant(plant, *loaded);
  auto absent = LoadPlantFile(dir / "nope.yaml");
  ASSERT_FALSE(absent.ok());
  EXPECT_EQ(absent.error().code, ErrorCode::kIo);
  std::filesystem::remove_all(dir);
}

TEST(PlantFile, ModelUnitsByNameOrNumber) {
  const std::string model = "box: {size: [1, 1, 1], origin: [0, 0, 0]}";
  auto units = [&](const std::string& u) -> Result<Plant> {
    return ParsePlantYaml(ReplaceOnce(kBase, model, "model: {file: m.glb, units: " + u + ", up_axis: y}"), "t.yaml");
  };
  EXPECT_EQ(units("cm")->facilities[1].shape.units, 0.01);
  EXPECT_EQ(units("0.5")->facilities[1].shape.units, 0.5);
  EXPECT_EQ(units("in")->facilities[1].shape.units, 0.0254);
  EXPECT_THAT(units("furlong").error().message,
              HasSubstr("t.yaml:31: facilities[1].model.units: expected a number (the model's unit in metres) or m, cm, mm, in, ft, got \"furlong\""));
  EXPECT_THAT(units("-1").error().message, HasSubstr("facilities[1].model.units: expected m, cm, mm, in, ft or the model's unit in metres (> 0)"));
}

// docs/plant-file.md's complete example is a valid plant file with the values it documents.
TEST(PlantFile, DocumentedExampleParses) {
  auto doc = ReadFile(std::string(PLANTSHADOW_SOURCE_DIR) + "/docs/plant-file.md");
  ASSERT_TRUE(doc.ok()) << doc.error().ToString();
  const size_t begin = doc->find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const size_t end = doc->find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  auto plant = ParsePlantYaml(doc->substr(begin + 8, end - begin - 8), "plant-file.md");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  EXPECT_TRUE(ValidateScene(*plant).ok());
  const SimulationSpec& sim = *plant->simulation;
  // The documented values are the defaults.
  const MechanicsModel m;
  EXPECT_EQ(sim.mechanics.tilt_error_offset_deg, m.tilt_error_offset_deg);
  EXPECT_EQ(sim.mechanics.stream_latency_s, m.stream_latency_s);
  EXPECT_EQ(sim.mechanics.acceleration_deg_s2, m.acceleration_deg_s2);
  const ImagingModel i;
  EXPECT_EQ(sim.imaging.hfov_wide_deg, i.hfov_wide_deg);
  EXPECT_EQ(sim.imaging.jpeg_quality, i.jpeg_quality);
  EXPECT_EQ(plant->facilities.at(0).shape.origin, Eigen::Vector3d(2.0, 0, 0));
  EXPECT_EQ(sim.landmark_true_position.at("LW1"), Eigen::Vector3d(0.0, 5.012, 3.0));
}

TEST(PlantFile, TagFamilies) {
  EXPECT_EQ(PlantFileTagFamilies().size(), 8u);
  EXPECT_EQ(TagFamilyCodeCount("tag16h5"), 30);
  EXPECT_EQ(TagFamilyCodeCount("tagStandard52h13"), 48714);
  EXPECT_FALSE(TagFamilyCodeCount("tag36h10").has_value());
  // A small family's range is enforced.
  EXPECT_THAT(ParseError(ReplaceOnce(ReplaceOnce(kBase, "tagStandard52h13", "tag16h5"), "tag_id: 11", "tag_id: 30")),
              HasSubstr("t.yaml:29: facilities[1].tag_id: expected a tag id from 0 to 29 (the family's codes), got 30"));
}

// The AMR footprint: optional section, strict values, written back.
TEST(PlantFile, AmrFootprint) {
  auto absent = ParsePlantYaml(kBase, "t.yaml");
  ASSERT_TRUE(absent.ok());
  EXPECT_FALSE(absent->amr_given);
  EXPECT_DOUBLE_EQ(absent->amr.RequiredClearance(), 0.3 + 0.1);  // defaults 0.6 m wide, 0.1 m margin
  const std::string with = ReplaceOnce(kBase, "simulation:\n", "amr: {width: 0.7, length: 1.1, safety_margin: 0.15}\nsimulation:\n");
  auto plant = ParsePlantYaml(with, "t.yaml");
  ASSERT_TRUE(plant.ok()) << plant.error().ToString();
  EXPECT_TRUE(plant->amr_given);
  EXPECT_DOUBLE_EQ(plant->amr.width, 0.7);
  EXPECT_DOUBLE_EQ(plant->amr.length, 1.1);
  EXPECT_DOUBLE_EQ(plant->amr.RequiredClearance(), 0.35 + 0.15);
  auto again = ParsePlantYaml(ToPlantYaml(*plant), "again.yaml");
  ASSERT_TRUE(again.ok()) << again.error().ToString();
  EXPECT_TRUE(again->amr_given);
  EXPECT_DOUBLE_EQ(again->amr.safety_margin, 0.15);
  const BadCase cases[] = {
      {"width: 0.7", "width: -0.7", "t.yaml:34: amr.width: expected a positive length in metres, got -0.7"},
      {"width: 0.7", "width: 700", "t.yaml:34: amr.width: expected metres and an AMR smaller than the hall (20 m), got 700"},
      {"width: 0.7, ", "", "t.yaml:34: amr.width: missing"},
      {"length: 1.1", "length: 0", "t.yaml:34: amr.length: expected a positive length in metres, got 0"},
      {"safety_margin: 0.15", "safety_margin: -0.1", "t.yaml:34: amr.safety_margin: expected a length >= 0 in metres"},
      {"safety_margin: 0.15", "margin: 0.1", "t.yaml:34: amr.margin: unknown key"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string("replacing ") + c.from + " by " + c.to);
    EXPECT_THAT(ParseError(ReplaceOnce(with, c.from, c.to)), HasSubstr(c.message));
  }
}

}  // namespace
}  // namespace plantshadow
