cmake_minimum_required(VERSION 3.22)
project(exomap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

option(EXOMAP_BUILD_TESTS "Build the test suite and benchmarks" ON)
# The session simulator exomap-sim (sim/, docs/simulator.md); the tests need it.
option(EXOMAP_BUILD_SIM "Build the simulator exomap-sim" ON)
if(EXOMAP_BUILD_TESTS AND NOT EXOMAP_BUILD_SIM AND NOT EXOMAP_FUZZ)
  message(FATAL_ERROR "EXOMAP_BUILD_TESTS=ON needs the simulator: the tests use exomap_sim. "
    "Configure with -DEXOMAP_BUILD_SIM=ON, or with -DEXOMAP_BUILD_TESTS=OFF to build without both.")
endif()
# Fuzzing (fuzz/, docs/fuzzing.md): with clang, builds only the libFuzzer targets and the
# parser sources they need, under ASan and UBSan; use a build dir of its own (deploy/fuzz.sh).
option(EXOMAP_FUZZ "Build only the libFuzzer targets (clang; its own build dir)" OFF)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(octomap REQUIRED)
find_package(Ceres REQUIRED)
find_package(ompl REQUIRED)
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(ZLIB REQUIRED)

# OMPL's CMake config defines no imported target (docs/operations.md, "Building"): wrap it.
add_library(exomap_ompl INTERFACE)
target_include_directories(exomap_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(exomap_ompl INTERFACE ${OMPL_LIBRARIES})

# Includes are written from the repository root: #include "core/session/session.h".
include_directories(${CMAKE_SOURCE_DIR})

if(EXOMAP_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

add_subdirectory(proto)
add_subdirectory(core)
add_subdirectory(api)
add_subdirectory(storage)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(import)

# The real-data folder: the public recordings and maps the data tests, the benchmarks and
# exomap-sim read (not shipped; docs/benchmarks.md, "Real data"). Every test and benchmark
# gets it as the compile definition EXOMAP_DATA_DIR (absolute and normalised: CMake makes a
# relative -D value absolute from the working directory, any other relative value is taken
# from the source tree), exomap-sim as the default of --data, and deploy/test.sh reads it
# from build/tests/data_dir.txt. Default: $EXOMAP_DATA_DIR when set at the first configure,
# else data/ in the source tree (ignored by git; absent in a fresh clone, so the data tests
# skip, naming what is missing).
if(DEFINED ENV{EXOMAP_DATA_DIR} AND NOT "$ENV{EXOMAP_DATA_DIR}" STREQUAL "")
  set(exomap_default_data_dir "$ENV{EXOMAP_DATA_DIR}")
else()
  set(exomap_default_data_dir "${CMAKE_SOURCE_DIR}/data")
endif()
set(EXOMAP_DATA_DIR "${exomap_default_data_dir}" CACHE PATH
  "Folder of the real recordings the data tests and benchmarks read (docs/benchmarks.md)")
get_filename_component(EXOMAP_DATA_DIR_ABS "${EXOMAP_DATA_DIR}" ABSOLUTE
  BASE_DIR "${CMAKE_SOURCE_DIR}")

if(EXOMAP_BUILD_SIM)
  add_subdirectory(sim)
endif()
if(EXOMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
