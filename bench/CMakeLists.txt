# Benchmarks: each checks its own result against the truth before it reports.
# Not part of the default build (`make test` does not need them, and they are a
# seventh of its build time): `make bench` builds the `benchmarks` target.
# Each names the libraries it measures.
add_custom_target(benchmarks)
function(plantshadow_benchmark name)
  add_executable(${name} EXCLUDE_FROM_ALL ${name}.cc)
  add_dependencies(benchmarks ${name})
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE PLANTSHADOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  plantshadow_apply_flags(${name})
endfunction()

plantshadow_benchmark(accuracy_benchmark plantshadow_geometry plantshadow_survey opengv)
plantshadow_benchmark(geometry_benchmark plantshadow_geometry plantshadow_survey opengv)
plantshadow_benchmark(vision_benchmark plantshadow_vision PkgConfig::APRILTAG)
plantshadow_benchmark(sim_benchmark plantshadow_camera_sim plantshadow_scan plantshadow_vision)
plantshadow_benchmark(scan_benchmark plantshadow_capture plantshadow_camera_sim plantshadow_survey)
plantshadow_benchmark(hall_benchmark plantshadow_camera_sim plantshadow_scan plantshadow_survey plantshadow_vision)
plantshadow_benchmark(drivers_benchmark plantshadow_camera_emulator plantshadow_camera_vapix plantshadow_camera_onvif
                      plantshadow_camera_sim)
plantshadow_benchmark(export_benchmark plantshadow_export plantshadow_model)
plantshadow_benchmark(flow_benchmark plantshadow_flow)
plantshadow_benchmark(joint_benchmark plantshadow_survey plantshadow_plant)
plantshadow_benchmark(history_benchmark plantshadow_watch plantshadow_capture plantshadow_history)
plantshadow_benchmark(serve_benchmark plantshadow_server plantshadow_history PkgConfig::HTTPLIB)

# Every benchmark source has its line above.
file(GLOB bench_on_disk RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(src IN LISTS bench_on_disk)
  get_filename_component(name ${src} NAME_WE)
  if(NOT TARGET ${name})
    message(FATAL_ERROR "bench/${src} has no plantshadow_benchmark() line in bench/CMakeLists.txt")
  endif()
endforeach()
