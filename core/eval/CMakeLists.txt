target_sources(exomap_core PRIVATE
  trajectory_alignment.cc
  trajectory_metrics.cc
  point_index.cc
  change_metrics.cc
  map_metrics.cc
)
