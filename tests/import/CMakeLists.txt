# The importers (import/): parsers on real and on broken input, and the end-to-end imports.
exomap_add_test(exomap_import_test
  SOURCES
    bag_reader_test.cc
    cdr_test.cc
    session_builder_test.cc
    mcap_bad_input_test.cc
  LIBS exomap_import yaml-cpp SQLite::SQLite3)

# Needs node and `npm ci --prefix tests/import/fixtures`; skips with a message otherwise.
exomap_add_test(exomap_import_rosbag2_test
  SOURCES
    file_sources_test.cc
    fixture_bags.cc
    rosbag2_import_test.cc
  LIBS exomap_import)
