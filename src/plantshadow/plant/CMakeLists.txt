plantshadow_library(plant DEPS plantshadow_core plantshadow_geometry yaml-cpp)

# Built-in scenarios (scenarios.h): every ${PROJECT_SOURCE_DIR}/scenarios/*.yaml is
# embedded into the library (cmake/PlantshadowEmbed.cmake), so the binary needs no
# source tree at run time.
file(GLOB plantshadow_scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
plantshadow_embed_files(TARGET plantshadow_plant OUTPUT embedded_scenarios.cc NAMESPACE plantshadow::internal
                        FUNCTION EmbeddedScenarios KEY NAME_WE FILES ${plantshadow_scenario_files})
