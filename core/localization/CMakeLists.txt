target_sources(exomap_core PRIVATE
  localizer.cc
  walk_tracker.cc
  pose_fusion.cc
)
