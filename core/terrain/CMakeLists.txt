target_sources(exomap_core PRIVATE
  elevation_builder.cc
  elevation_map.cc
  elevation_serialization.cc
  merged_elevation.cc
  overhang_filter.cc
  place_clusters.cc
  terrain_export.cc
  terrain_options.cc
)
