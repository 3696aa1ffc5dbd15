exomap_add_test(planning_test
  SOURCES navigation_grid_test.cc footprint_test.cc roadmap_test.cc roadmap_map_test.cc
  LIBS exomap_core)
