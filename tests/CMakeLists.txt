find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# exomap_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable, discovered by ctest.
# Tests find the source tree (and ../shared/data beside it) through EXOMAP_SOURCE_DIR.
function(exomap_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    EXOMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" EXOMAP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

# exomap_add_benchmark(NAME SOURCES ... LIBS ...): a Google Benchmark executable in
# build/bench/; not part of ctest (benchmarks are run by hand, see docs/benchmarks.md).
function(exomap_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_compile_definitions(${name} PRIVATE
    EXOMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" EXOMAP_BINARY_DIR="${CMAKE_BINARY_DIR}")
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
