# The session simulator (docs/simulator.md): the exomap_sim library (worlds, renderer, walks,
# sessions, scenarios, importers) and the tools exomap-sim and exomap-sim-import.
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)  # SDF worlds (libtinyxml2-dev)
add_library(exomap_sim STATIC
  world.cc
  texture.cc
  mesh.cc
  renderer.cc
  walk.cc
  changes.cc
  session_sim.cc
  ground_truth.cc
  scenario.cc
  scenario_catalog.cc
  trajectory.cc
  textures_photo.cc
  import/place_labels.cc
  import/occupancy_import.cc
  import/top_view.cc
  import/sdf_import.cc
  euroc_scenario.cc
)
target_link_libraries(exomap_sim PUBLIC
  exomap_client exomap_core embree yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::TINYXML2)

# The tool: build/bin/exomap-sim, with the scenarios copied next to it (build/bin/scenarios).
add_executable(exomap-sim exomap_sim_main.cc sim_usage.cc)
target_link_libraries(exomap-sim PRIVATE exomap_sim CLI11::CLI11)
target_compile_definitions(exomap-sim PRIVATE
  EXOMAP_VERSION="${PROJECT_VERSION}"
  EXOMAP_DATA_DIR="${EXOMAP_DATA_DIR_ABS}")  # the default of --data

add_executable(exomap-sim-import import/import_main.cc)
target_link_libraries(exomap-sim-import PRIVATE exomap_sim CLI11::CLI11)

# Scenarios are data, found at run time (docs/simulator.md, "Where scenarios are found"):
# --scenarios DIR, else scenarios/ next to the binary, else ../share/exomap/scenarios from it.
# The build copies them next to build/bin/exomap-sim; a changed scenario file is copied again
# at the next build (configure_file makes it a configure dependency).
file(GLOB_RECURSE exomap_sim_scenario_files CONFIGURE_DEPENDS
  RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/scenarios" "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*")
foreach(file IN LISTS exomap_sim_scenario_files)
  configure_file(scenarios/${file} "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/scenarios/${file}" COPYONLY)
endforeach()

include(GNUInstallDirs)
install(TARGETS exomap-sim exomap-sim-import RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/exomap/scenarios)
