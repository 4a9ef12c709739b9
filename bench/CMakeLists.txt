# Benchmarks: each checks its own result against the truth before it reports.
# Not part of the default build (`make test` does not need them, and they are a
# seventh of its build time): `make bench` builds the `benchmarks` target.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_custom_target(benchmarks)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  add_dependencies(benchmarks ${name})
  plantshadow_link_all(${name})
  target_link_libraries(${name} PRIVATE benchmark::benchmark CLI11::CLI11 nlohmann_json::nlohmann_json opengv)
  plantshadow_apply_flags(${name})
endforeach()
