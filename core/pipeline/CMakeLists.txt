target_sources(exomap_core PRIVATE
  layer_blobs.cc
  layer_parts.cc
  map_layers.cc
  merge_pipeline.cc
  merge_pipeline_admin.cc
  merge_pipeline_retries.cc
  session_maps.cc
  session_submap.cc
)
