# tests of core/common
exomap_add_test(parallel_test SOURCES parallel_test.cc LIBS exomap_core)
exomap_add_test(file_bytes_test SOURCES file_bytes_test.cc LIBS exomap_core)
exomap_add_test(host_port_test SOURCES host_port_test.cc LIBS exomap_core)
exomap_add_test(uuid_test SOURCES uuid_test.cc LIBS exomap_core)
exomap_add_test(union_find_test SOURCES union_find_test.cc LIBS exomap_core)
exomap_add_test(stopwatch_test SOURCES stopwatch_test.cc LIBS exomap_core)
exomap_add_test(blob_header_test SOURCES blob_header_test.cc LIBS exomap_core)
