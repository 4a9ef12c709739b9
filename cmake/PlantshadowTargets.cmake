# Helpers that give every folder under src/plantshadow/ the same shape:
# one static library per folder from its *.cc files, one GoogleTest executable
# from the *_test.cc files beside them, warnings as errors on our own code.

set(PLANTSHADOW_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Werror
    # GCC 12 reports false -Wrestrict on std::string concatenation at -O3 (GCC bug 105651).
    -Wno-restrict)

function(plantshadow_apply_flags target)
  target_compile_options(${target} PRIVATE ${PLANTSHADOW_WARNINGS})
  if(PLANTSHADOW_SANITIZE)
    # GCC 12 with -fsanitize reports false -Wmaybe-uninitialized inside <regex> and
    # <functional>; the release build keeps the warning as an error.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined -Wno-maybe-uninitialized)
    # Eigen switches to its own aligned malloc under ASan, but Debian's libceres.a
    # was built without it; both instantiate the same templates, so memory from
    # one would be freed by the other. glibc's malloc is 16-byte aligned, all
    # that Eigen needs without AVX, so keep Eigen on plain malloc everywhere.
    target_compile_definitions(${target} PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# plantshadow_library(NAME [DIR dir] DEPS ... [TEST_DEPS ...])
#   A driver in a subfolder (camera/sim) is a library of its own: NAME camera_sim.
#   Library target plantshadow_NAME (alias plantshadow::NAME) from DIR/*.cc
#   (DIR defaults to the current folder), excluding *_test.cc and *_benchmark.cc;
#   test target plantshadow_NAME_tests from DIR/*_test.cc, registered with CTest.
function(plantshadow_library name)
  cmake_parse_arguments(ARG "" "DIR" "DEPS;TEST_DEPS" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  file(GLOB all_sources CONFIGURE_DEPENDS ${ARG_DIR}/*.cc)
  set(lib_sources)
  set(test_sources)
  foreach(src IN LISTS all_sources)
    if(src MATCHES "_test\\.cc$")
      list(APPEND test_sources ${src})
    elseif(NOT src MATCHES "_benchmark\\.cc$")
      list(APPEND lib_sources ${src})
    endif()
  endforeach()
  set(target plantshadow_${name})
  add_library(${target} STATIC ${lib_sources})
  add_library(plantshadow::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS})
  plantshadow_apply_flags(${target})
  set_property(GLOBAL APPEND PROPERTY PLANTSHADOW_ALL_LIBRARIES ${target})
  if(PLANTSHADOW_BUILD_TESTS AND test_sources)
    add_executable(${target}_tests ${test_sources})
    target_link_libraries(${target}_tests PRIVATE ${target} ${ARG_TEST_DEPS} GTest::gmock GTest::gtest_main)
    target_compile_definitions(${target}_tests PRIVATE
      PLANTSHADOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    plantshadow_apply_flags(${target}_tests)
    gtest_discover_tests(${target}_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${name})
  endif()
endfunction()

# Links `target` against every plantshadow library defined so far (apps, benchmarks).
function(plantshadow_link_all target)
  get_property(libs GLOBAL PROPERTY PLANTSHADOW_ALL_LIBRARIES)
  target_link_libraries(${target} PRIVATE ${libs})
endfunction()
