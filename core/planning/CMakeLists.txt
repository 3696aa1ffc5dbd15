target_sources(exomap_core PRIVATE
  cell_sampler.cc
  footprint.cc
  grid_astar.cc
  lattice_bridge.cc
  navigation_grid.cc
  planner_options.cc
  prm_builder.cc
  roadmap.cc
  roadmap_graph.cc
  roadmap_query.cc
  roadmap_repair.cc
  roadmap_serialize.cc
)
