# tests of core/pipeline (on a real SQLite store in a temporary directory)
exomap_add_test(map_layers_test SOURCES map_layers_test.cc LIBS exomap_core exomap_storage)
