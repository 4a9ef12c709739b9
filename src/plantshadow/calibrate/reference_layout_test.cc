#include "plantshadow/calibrate/reference_layout.h"

#include <gtest/gtest.h>

#include "plantshadow/camera/sim/scene.h"
#include "plantshadow/plant/scenarios.h"

namespace plantshadow {
namespace {

// The reference layout of a simulated plant is the scene the virtual camera renders.
TEST(ReferenceLayout, MatchesTheVirtualCamerasScene) {
  const Plant plant = LoadScenario("paper-line").value();
  auto layout = ReferenceLayoutFromPlant(plant);
  ASSERT_TRUE(layout.ok()) << layout.error().ToString();
  auto scene = BuildScene(plant);
  ASSERT_TRUE(scene.ok());
  EXPECT_EQ(layout->tags.size(), scene->tags.size());
  for (const SceneTag& st : scene->tags) {
    const ReferenceTag* t = layout->Find(st.tag_id);
    ASSERT_NE(t, nullptr) << st.tag_id;
    const auto corners = st.QuadCornersInTag();
    for (size_t i = 0; i < 4; ++i)
      EXPECT_LT((t->corners_in_plant[i] - st.plant_from_tag * corners[i]).norm(), 1e-9) << st.tag_id;
  }
  EXPECT_EQ(layout->pose_source, "simulation truth");
}

TEST(ReferenceLayout, WithoutSimulationOnlyLandmarksUnlessAsked) {
  Plant plant = LoadScenario("paper-line").value();
  plant.simulation.reset();
  ReferenceLayoutOptions options;
  options.plant_from_camera = Rigid3d();
  auto layout = ReferenceLayoutFromPlant(plant, options);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->tags.size(), plant.landmarks.size());
  options.marks_at_expected_pose = true;
  layout = ReferenceLayoutFromPlant(plant, options);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->tags.size(), plant.landmarks.size() + plant.facilities.size());
}

}  // namespace
}  // namespace plantshadow
