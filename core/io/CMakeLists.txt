target_sources(exomap_core PRIVATE
  g2o.cc
  ply.cc
)
target_sources(exomap_core PRIVATE tum.cc)
target_sources(exomap_core PRIVATE pcd.cc)
