# The CLI: one file per subcommand, each registering itself with command.h.
add_executable(plantshadow
  calibrate_command.cc camera_sim_command.cc capture_command.cc capture_options.cc demo_command.cc
  detect_command.cc export_command.cc flow_command.cc history_command.cc main.cc markers_command.cc
  plant_command.cc scenario_command.cc serve_command.cc sim_command.cc solve_command.cc version_command.cc
  watch_command.cc)
# The CLI stands above every layer; it names the libraries its subcommands use.
set(PLANTSHADOW_CLI_LIBRARIES plantshadow_core plantshadow_plant plantshadow_model plantshadow_vision
    plantshadow_markers plantshadow_camera plantshadow_camera_sim plantshadow_camera_factory plantshadow_camera_emulator plantshadow_export
    plantshadow_flow plantshadow_history plantshadow_capture plantshadow_calibrate plantshadow_watch
    plantshadow_server)
target_link_libraries(plantshadow PRIVATE ${PLANTSHADOW_CLI_LIBRARIES})
target_link_libraries(plantshadow PRIVATE CLI11::CLI11)
plantshadow_apply_flags(plantshadow)
target_link_libraries(plantshadow PRIVATE nlohmann_json::nlohmann_json)

# CLI tests that run the built binary (one file per subcommand under tests/).
if(PLANTSHADOW_BUILD_TESTS)
  set(cli_test_sources
      tests/camera_sim_command_test.cc tests/capture_command_test.cc tests/detect_command_test.cc
      tests/flow_command_test.cc tests/watch_command_test.cc)
  if(cli_test_sources)
    add_executable(plantshadow_cli_tests ${cli_test_sources})
    target_link_libraries(plantshadow_cli_tests PRIVATE plantshadow_core plantshadow_camera plantshadow_vision plantshadow_history
                                                        plantshadow_server)
    target_link_libraries(plantshadow_cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
    target_compile_definitions(plantshadow_cli_tests PRIVATE PLANTSHADOW_CLI="$<TARGET_FILE:plantshadow>")
    add_dependencies(plantshadow_cli_tests plantshadow)
    plantshadow_apply_flags(plantshadow_cli_tests)
    gtest_discover_tests(plantshadow_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
  endif()
endif()
