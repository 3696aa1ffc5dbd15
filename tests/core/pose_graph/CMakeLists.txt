# tests of core/pose_graph
exomap_add_test(pose_graph_g2o_benchmarks_test SOURCES g2o_benchmarks_test.cc LIBS exomap_core
  DATA_TESTS *)
exomap_add_test(pose_graph_test SOURCES pose_graph_test.cc LIBS exomap_core)
exomap_add_test(multi_session_test SOURCES multi_session_test.cc LIBS exomap_core)
exomap_add_test(pose_graph_g2o_outliers_test SOURCES g2o_outliers_test.cc LIBS exomap_core
  DATA_TESTS *)
