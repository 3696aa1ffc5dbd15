# tests of sim
# exomap_sim: the session simulator (worlds, renderer, walks, sessions, scenarios).
find_package(embree 3 REQUIRED)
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
)
target_link_libraries(exomap_sim PUBLIC
  exomap_client exomap_core embree yaml-cpp nlohmann_json::nlohmann_json)

# The tool: build/bin/exomap-sim.
add_executable(exomap-sim exomap_sim_main.cc)
target_link_libraries(exomap-sim PRIVATE exomap_sim CLI11::CLI11)
target_compile_definitions(exomap-sim PRIVATE
  EXOMAP_SIM_SCENARIOS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
  EXOMAP_DATA_DIR="${EXOMAP_DATA_DIR_ABS}")  # the default of --data

# --- simB (append-only block): importers, top view, photo textures, TUM trajectories ---
target_sources(exomap_sim PRIVATE
  tum_io.cc
  import/place_labels.cc
  import/occupancy_import.cc
  import/top_view.cc
  import/mini_xml.cc
  import/sdf_import.cc
  textures_photo.cc
  scenarios/euroc/euroc_scenario.cc
)
add_executable(exomap-sim-import import/import_main.cc)
target_link_libraries(exomap-sim-import PRIVATE exomap_sim CLI11::CLI11)
exomap_add_test(tum_io_test SOURCES tum_io_test.cc LIBS exomap_sim
  DATA_TESTS TumIoTest.ReadsRealEurocFilesWithTheirPathLengths)
exomap_add_test(occupancy_import_test SOURCES occupancy_import_test.cc LIBS exomap_sim
  DATA_TESTS OccupancyImportTest.WillowBuildingImportsWithLabels)
exomap_add_test(sdf_import_test SOURCES sdf_import_test.cc LIBS exomap_sim
  DATA_TESTS SdfImportTest.Turtlebot3HouseImportsWallsFurnitureAndLabels)
exomap_add_test(textures_photo_test SOURCES textures_photo_test.cc LIBS exomap_sim
  DATA_TESTS PhotoTexturesTest.RealPhotoWallsGiveOrbFeatures)
exomap_add_test(euroc_scenario_test SOURCES euroc_scenario_test.cc LIBS exomap_sim
  DATA_TESTS EurocScenarioTest.OneFlightUsesRealGroundTruthAndRealOdometry
    EurocScenarioTest.SixSessionsTwoDaysAndDayTwoChanges
    EurocScenarioTest.SameSeedGivesByteIdenticalBundles)
# --- end simB ---

# --- simA tests ---
exomap_add_test(sim_world_test SOURCES world_test.cc LIBS exomap_sim)
exomap_add_test(sim_mesh_test SOURCES mesh_test.cc LIBS exomap_sim)
exomap_add_test(sim_renderer_test SOURCES renderer_test.cc LIBS exomap_sim)
exomap_add_test(sim_texture_test SOURCES texture_test.cc LIBS exomap_sim)
exomap_add_test(sim_session_test SOURCES session_sim_test.cc LIBS exomap_sim)
exomap_add_test(sim_scenario_test SOURCES scenario_test.cc LIBS exomap_sim)
