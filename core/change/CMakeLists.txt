target_sources(exomap_core PRIVATE
  change_detection.cc
  octree_build.cc
  octree_voxels.cc
  session_motion.cc
  body_carving.cc
  submap_placement.cc
)
