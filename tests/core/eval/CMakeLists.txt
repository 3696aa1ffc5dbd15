# tests of core/eval (and the TUM reader it uses, core/io/tum)
exomap_add_test(trajectory_metrics_test SOURCES trajectory_metrics_test.cc LIBS exomap_core
  DATA_TESTS TrajectoryMetricsTest.RealVislamEstimateOnEurocV101HasPlausibleError)
exomap_add_test(tum_test SOURCES tum_test.cc LIBS exomap_core
  DATA_TESTS TumTest.ReadsRealEurocGroundTruthAndBothKindsOfEstimate)
exomap_add_test(change_metrics_test SOURCES change_metrics_test.cc LIBS exomap_core)
exomap_add_test(map_metrics_test SOURCES map_metrics_test.cc LIBS exomap_core)
