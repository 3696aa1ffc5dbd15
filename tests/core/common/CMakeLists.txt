# tests of core/common
exomap_add_test(parallel_test SOURCES parallel_test.cc LIBS exomap_core)
