plantshadow_library(plant
  SOURCES cameras.cc floor.cc floor_file.cc hall_truth.cc line_of_sight.cc plant.cc plant_file.cc scenarios.cc
          scene_check.cc
  TESTS cameras_test.cc floor_test.cc hall_truth_test.cc line_of_sight_test.cc plant_file_test.cc plant_test.cc
        scenarios_test.cc scene_check_test.cc
  PUBLIC plantshadow_core plantshadow_geometry
  PRIVATE yaml-cpp)

# Built-in scenarios (scenarios.h): every ${PROJECT_SOURCE_DIR}/scenarios/*.yaml is
# embedded into the library (cmake/PlantshadowEmbed.cmake), so the binary needs no
# source tree at run time.
file(GLOB plantshadow_scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
plantshadow_embed_files(TARGET plantshadow_plant OUTPUT embedded_scenarios.cc NAMESPACE plantshadow::internal
                        FUNCTION EmbeddedScenarios KEY NAME_WE FILES ${plantshadow_scenario_files})
