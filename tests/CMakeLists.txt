find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test support: where the real data lives (../shared/data or CITYWALL_TEST_DATA).
add_library(cw_test_support INTERFACE)
target_include_directories(cw_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(cw_test_support INTERFACE
  CW_DEFAULT_TEST_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  CW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# cw_add_test_executable(<name> SOURCES ... DEPS ... [LABELS ...] [RESOURCE_LOCK ...]): one
# GoogleTest executable, each test its own ctest test. GL tests (files *GLTest.cpp) carry the label
# `gl`. Tests naming the same RESOURCE_LOCK never run at once (ctest -j keeps the rest parallel).
function(cw_add_test_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS;RESOURCE_LOCK" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} cw_test_support GTest::gtest GTest::gtest_main)
  cw_set_warnings(${name})
  # Test sources are drivers: the code under test is in the -O3 libraries. -O1 keeps the tests'
  # own loops fast and takes a third off compiling gtest's macro expansions (measured: 8.9 s at -O3,
  # 6.2 s at -O1 for WallCommandTest.cpp).
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  cw_precompile_headers(${name} <gtest/gtest.h>)
  set(properties ENVIRONMENT "CW_TEST_BINARY_DIR=${PROJECT_BINARY_DIR}")
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  if(ARG_RESOURCE_LOCK)
    list(APPEND properties RESOURCE_LOCK "${ARG_RESOURCE_LOCK}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

# Built, never run by ctest: every public header compiled alone, and the benchmarks. `./run sanitize`
# leaves them out, since a sanitizer adds nothing to what they show and they cost a third of its build.
option(CW_BUILD_HEADER_CHECKS_AND_BENCHMARKS "Build the header checks and the benchmarks" ON)
if(CW_BUILD_HEADER_CHECKS_AND_BENCHMARKS)
  add_subdirectory(headers)
  add_subdirectory(bench)
endif()
add_subdirectory(core)
add_subdirectory(materials)
add_subdirectory(scene)
add_subdirectory(generalization)
add_subdirectory(shaders)
add_subdirectory(render)
add_subdirectory(render_gl)
add_subdirectory(tracking)
add_subdirectory(calibration)
add_subdirectory(textures)
add_subdirectory(photomodel)
add_subdirectory(fuzz)
add_subdirectory(app)
