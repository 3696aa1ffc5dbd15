target_sources(exomap_core PRIVATE
  intra_session_loops.cc
  keyframe_blobs.cc
  keyframe_features.cc
  map_merger.cc
  merge_candidates.cc
  merge_graph.cc
  merge_stage.cc
)
