# Benchmarks: each checks its own result against the truth before it reports.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  plantshadow_link_all(${name})
  target_link_libraries(${name} PRIVATE benchmark::benchmark CLI11::CLI11 nlohmann_json::nlohmann_json opengv)
  plantshadow_apply_flags(${name})
endforeach()
