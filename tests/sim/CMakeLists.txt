# Tests of the simulator (sim/): they link its library exomap_sim.
exomap_add_test(sim_trajectory_test SOURCES trajectory_test.cc LIBS exomap_sim
  DATA_TESTS TrajectoryTest.RealEurocFlightHasThePapersPathLength)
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
exomap_add_test(sim_world_test SOURCES world_test.cc LIBS exomap_sim)
exomap_add_test(sim_mesh_test SOURCES mesh_test.cc LIBS exomap_sim)
exomap_add_test(sim_renderer_test SOURCES renderer_test.cc LIBS exomap_sim)
exomap_add_test(sim_texture_test SOURCES texture_test.cc LIBS exomap_sim)
exomap_add_test(sim_session_test SOURCES session_sim_test.cc LIBS exomap_sim)
exomap_add_test(sim_scenario_test SOURCES scenario_test.cc LIBS exomap_sim)
# Runs the real exomap-sim (tests/integration's RunBinary).
exomap_add_test(exomap_sim_cli_test SOURCES exomap_sim_cli_test.cc LIBS exomap_test_daemon)
target_compile_definitions(exomap_sim_cli_test PRIVATE EXOMAP_VERSION="${PROJECT_VERSION}")
add_dependencies(exomap_sim_cli_test exomap-sim)
