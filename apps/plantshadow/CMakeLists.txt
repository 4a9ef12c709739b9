# The CLI: one file per subcommand, each registering itself with command.h.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(plantshadow ${command_sources})
plantshadow_link_all(plantshadow)
target_link_libraries(plantshadow PRIVATE CLI11::CLI11)
plantshadow_apply_flags(plantshadow)
