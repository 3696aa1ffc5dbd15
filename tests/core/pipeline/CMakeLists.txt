# tests of core/pipeline (on a real SQLite store in a temporary directory)
exomap_add_test(map_layers_test SOURCES map_layers_test.cc LIBS exomap_core exomap_storage)
exomap_add_test(merge_pipeline_test SOURCES merge_pipeline_test.cc LIBS exomap_core exomap_storage exomap_sim)
exomap_add_test(submap_blob_test SOURCES submap_blob_test.cc LIBS exomap_core)
exomap_add_test(settled_sessions_blob_test SOURCES settled_sessions_blob_test.cc
  LIBS exomap_core exomap_storage)
