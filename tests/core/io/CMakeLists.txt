# tests of core/io
exomap_add_test(g2o_test SOURCES g2o_test.cc LIBS exomap_core
  DATA_TESTS G2oTest.ParsesTheParkingGarageBenchmark)
exomap_add_test(ply_test SOURCES ply_test.cc LIBS exomap_core)
exomap_add_test(pcd_test SOURCES pcd_test.cc LIBS exomap_core
  DATA_TESTS PcdTest.ReadsTheRealCompressedScans)
