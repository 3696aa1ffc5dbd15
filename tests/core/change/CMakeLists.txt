# tests of core/change
exomap_add_test(change_detection_test SOURCES change_detection_test.cc LIBS exomap_core)
exomap_add_test(octree_io_test SOURCES octree_io_test.cc LIBS exomap_core)
exomap_add_test(submap_placement_test SOURCES submap_placement_test.cc LIBS exomap_core)
