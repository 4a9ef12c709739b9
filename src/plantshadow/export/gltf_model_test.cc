#include "plantshadow/export/gltf_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <tuple>

#include <nlohmann/json.hpp>

#include "plantshadow/export/exporter.h"
#include "plantshadow/testing/export_test_util.h"
#include "plantshadow/testing/npm_test_util.h"

namespace plantshadow {
namespace {

int Run(const std::string& cmd, std::string* output) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return -1;
  char buf[1024];
  while (std::fgets(buf, sizeof(buf), p)) *output += buf;
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The Khronos validator (tests/node); installs it with npm on first use.
// Any trouble (no node, no npm, no network) fails the test: never a silent pass.
void ExpectValidGlb(const std::filesystem::path& glb) {
  const auto node_dir = testing::SourceDir() / "tests" / "node";
  {
    std::string out;
    const int rc = Run(npm_test::OnceUnderLock(node_dir.string(),
                                               "( cd '" + node_dir.string() + "' && npm ci --no-audit --no-fund )"),
                       &out);
    ASSERT_EQ(rc, 0) << "npm ci of the glTF validator failed (is npm installed and the registry reachable?):\n" << out;
  }
  std::string out;
  const int rc = Run("node '" + (node_dir / "validate_gltf.js").string() + "' '" + glb.string() + "'", &out);
  ASSERT_NE(rc, 2) << "the validator did not run:\n" << out;
  const auto line = out.find('{');
  ASSERT_NE(line, std::string::npos) << out;
  const auto report = nlohmann::json::parse(out.substr(line), nullptr, false);
  ASSERT_FALSE(report.is_discarded()) << out;
  EXPECT_EQ(report["errors"], 0) << out;
  EXPECT_EQ(report["warnings"], 0) << out;
  EXPECT_EQ(rc, 0) << out;
}

TEST(GltfModelTest, KhronosValidatorReportsNoErrorsOrWarnings) {
  Plant plant;
  Shadow shadow;
  testing::SmallPlant(&plant, &shadow);
  const auto dir = testing::TempDir("glb");
  ExportOptions options;
  options.formats = {ExportFormat::kGlb};
  options.model_dir = testing::ModelsDir();
  // Every shipped model too (OBJ and STL, with their round and flat parts).
  int k = 0;
  for (const char* model : {"conveyor.obj", "shelf.obj", "press.stl"}) {
    const Facility f = testing::ModelFacility("M" + std::to_string(k), 20 + k, model, "model");
    plant.facilities.push_back(f);
    shadow.facilities.push_back(testing::Found(f, 3.0 + 5.0 * k, 12.0, 10.0 * k));
    ++k;
  }
  ASSERT_TRUE(ExportShadow(plant, shadow, options, dir).ok());
  ExpectValidGlb(dir / "layout.glb");
}

// The small plant's GLB and its JSON chunk (GLB: a 12-byte header "glTF",
// then the JSON chunk's length, type and text, then the BIN chunk).
struct SmallPlantGlb {
  Plant plant;
  Shadow shadow;
  std::string glb;
  std::uint32_t json_len = 0;
  nlohmann::json gltf;
};

SmallPlantGlb RenderSmallPlantGlb() {
  SmallPlantGlb out;
  testing::SmallPlant(&out.plant, &out.shadow);
  auto meshes = FacilityMeshes::Load(out.plant, testing::ModelsDir());
  EXPECT_TRUE(meshes.ok()) << meshes.error().ToString();
  if (!meshes.ok()) return out;
  auto glb = RenderGlb(out.plant, out.shadow, *meshes, GltfOptions());
  EXPECT_TRUE(glb.ok());
  if (!glb.ok() || glb->size() <= 20) return out;
  out.glb = *glb;
  std::memcpy(&out.json_len, out.glb.data() + 12, 4);
  out.gltf = nlohmann::json::parse(out.glb.substr(20, out.json_len));
  return out;
}

TEST(GltfModelTest, HoldsFacilitiesAtTheirPosesWithIdsInExtras) {
  const SmallPlantGlb r = RenderSmallPlantGlb();
  ASSERT_FALSE(r.glb.empty());
  EXPECT_EQ(r.glb.substr(0, 4), "glTF");
  const Shadow& shadow = r.shadow;
  const auto& gltf = r.gltf;
  const auto& nodes = gltf["nodes"];
  int facilities = 0;
  for (const auto& n : nodes) {
    if (!n.contains("extras") || !n["extras"].contains("facility_id")) continue;
    ++facilities;
    const FacilityResult* f = shadow.FindFacility(n["extras"]["facility_id"]);
    ASSERT_NE(f, nullptr);
    EXPECT_TRUE(f->found);
    EXPECT_NEAR(n["translation"][0].get<double>(), f->plant_from_facility.position.x(), 1e-12);
    EXPECT_NEAR(n["translation"][1].get<double>(), f->plant_from_facility.position.y(), 1e-12);
    // rotation about z by yaw: quaternion (0, 0, sin(yaw/2), cos(yaw/2)).
    EXPECT_NEAR(n["rotation"][2].get<double>(), std::sin(f->plant_from_facility.yaw / 2), 1e-12);
    EXPECT_EQ(n["extras"]["tag_id"], f->tag_id);
  }
  EXPECT_EQ(facilities, 2);
  // The root turns P (z up) into glTF's y up: Rx(-90 deg).
  const auto& root = nodes[gltf["scenes"][0]["nodes"][0].get<int>()];
  EXPECT_NEAR(root["rotation"][0].get<double>(), -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(root["rotation"][3].get<double>(), std::sqrt(0.5), 1e-12);
}

// Every primitive has normals, one per position; the box facility (B1,
// "machine") keeps 24 vertices whose normals are the 6 axis directions:
// flat-shaded boxes stay flat.
TEST(GltfModelTest, EveryMeshHasNormalsAndBoxesStayFlat) {
  const SmallPlantGlb r = RenderSmallPlantGlb();
  ASSERT_FALSE(r.glb.empty());
  const auto& gltf = r.gltf;
  const char* bin = r.glb.data() + 20 + r.json_len + 8;  // BIN chunk payload
  int box_meshes = 0;
  for (const auto& mesh : gltf["meshes"]) {
    for (const auto& prim : mesh["primitives"]) {
      ASSERT_TRUE(prim["attributes"].contains("NORMAL")) << mesh["name"];
      const auto& pos = gltf["accessors"][prim["attributes"]["POSITION"].get<int>()];
      const auto& nrm = gltf["accessors"][prim["attributes"]["NORMAL"].get<int>()];
      EXPECT_EQ(nrm["count"], pos["count"]);
      if (mesh["name"] != "machine") continue;
      ++box_meshes;
      EXPECT_EQ(nrm["count"], 24);
      const auto& view = gltf["bufferViews"][nrm["bufferView"].get<int>()];
      std::vector<float> n(3 * nrm["count"].get<size_t>());
      std::memcpy(n.data(), bin + view.value("byteOffset", 0), n.size() * sizeof(float));
      std::map<std::tuple<int, int, int>, int> directions;
      for (size_t k = 0; k < n.size(); k += 3) {
        const Eigen::Vector3f v(n[k], n[k + 1], n[k + 2]);
        EXPECT_NEAR(v.cwiseAbs().maxCoeff(), 1.0f, 1e-6f);
        EXPECT_NEAR(v.norm(), 1.0f, 1e-6f);
        ++directions[{static_cast<int>(std::lround(v.x())), static_cast<int>(std::lround(v.y())),
                      static_cast<int>(std::lround(v.z()))}];
      }
      EXPECT_EQ(directions.size(), 6u);
      for (const auto& [d, count] : directions) EXPECT_EQ(count, 4);
    }
  }
  EXPECT_EQ(box_meshes, 1);
}

}  // namespace
}  // namespace plantshadow
