find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# exomap_add_test(NAME SOURCES ... LIBS ... [DATA_TESTS pattern...] [FIXTURE_BAG_TESTS pattern...]):
# one GoogleTest executable, discovered by ctest.
# Tests find the source tree through EXOMAP_SOURCE_DIR and the real-data folder through
# EXOMAP_DATA_DIR (exomap::testing::RealData() in tests/missing_data.h).
# DATA_TESTS: gtest filter patterns (Suite.Name, * as wildcard) of the tests that need that
# real data; they get the ctest label `data`, skip naming the missing path when it is
# absent, and deploy/test.sh fails when one skips while that data exists.
# FIXTURE_BAG_TESTS: tests that also need the ROS 2 bags tests/import/fixtures generates
# from it (node and its npm packages): labels `data` and `fixture_bags`.

# The real-data folder (EXOMAP_DATA_DIR_ABS, set in the top-level CMakeLists.txt):
# deploy/test.sh reads where the data tests look from build/tests/data_dir.txt.
file(WRITE "${CMAKE_BINARY_DIR}/tests/data_dir.txt" "${EXOMAP_DATA_DIR_ABS}\n")

# One main for every test executable (tests/gtest_main.cc): a test that skipped itself exits
# 77, any failure 1. ctest's own "[  SKIPPED ]" pattern is replaced by a text no test prints,
# because GoogleTest prints that line for the tests of a failed SetUpTestSuite as well.
add_library(exomap_gtest_main STATIC gtest_main.cc)
target_link_libraries(exomap_gtest_main PUBLIC GTest::gtest)
set(EXOMAP_GTEST_PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77
  SKIP_REGULAR_EXPRESSION "exomap: exit code 77, not this text, marks a skipped test")

function(exomap_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;DATA_TESTS;FIXTURE_BAG_TESTS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock exomap_gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    EXOMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" EXOMAP_BINARY_DIR="${CMAKE_BINARY_DIR}"
    EXOMAP_DATA_DIR="${EXOMAP_DATA_DIR_ABS}")
  set(labelled ${T_DATA_TESTS} ${T_FIXTURE_BAG_TESTS})
  if(NOT labelled)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${EXOMAP_GTEST_PROPERTIES})
    return()
  endif()
  # One discovery per label set, each listing only its tests (ctest names stay Suite.Name).
  list(JOIN labelled ":" all_labelled)
  gtest_discover_tests(${name} TEST_FILTER "-${all_labelled}" DISCOVERY_TIMEOUT 60
    PROPERTIES ${EXOMAP_GTEST_PROPERTIES})
  if(T_DATA_TESTS)
    list(JOIN T_DATA_TESTS ":" data_filter)
    gtest_discover_tests(${name} TEST_FILTER "${data_filter}" DISCOVERY_TIMEOUT 60
      PROPERTIES ${EXOMAP_GTEST_PROPERTIES} LABELS data)
  endif()
  if(T_FIXTURE_BAG_TESTS)
    # gtest_discover_tests cannot pass a two-item LABELS, so the names it found get both
    # labels in a ctest include file read after its own.
    list(JOIN T_FIXTURE_BAG_TESTS ":" bag_filter)
    gtest_discover_tests(${name} TEST_FILTER "${bag_filter}" DISCOVERY_TIMEOUT 60
      TEST_LIST ${name}_fixture_bag_tests PROPERTIES ${EXOMAP_GTEST_PROPERTIES})
    set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_fixture_bag_labels.cmake)
    file(WRITE ${labels_file}
      "if(${name}_fixture_bag_tests)\n"
      "  set_tests_properties(\${${name}_fixture_bag_tests} PROPERTIES LABELS \"data;fixture_bags\")\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  endif()
endfunction()

# exomap_add_benchmark(NAME SOURCES ... LIBS ...): a Google Benchmark executable in
# build/bench/; not part of ctest (benchmarks are run by hand, see docs/benchmarks.md).
function(exomap_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_compile_definitions(${name} PRIVATE
    EXOMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" EXOMAP_BINARY_DIR="${CMAKE_BINARY_DIR}"
    EXOMAP_DATA_DIR="${EXOMAP_DATA_DIR_ABS}")
endfunction()

add_subdirectory(architecture)
add_subdirectory(core)
add_subdirectory(storage)
add_subdirectory(client)
add_subdirectory(import)
add_subdirectory(server)
add_subdirectory(integration)
add_subdirectory(sim)
add_subdirectory(bench)
add_subdirectory(deploy)
