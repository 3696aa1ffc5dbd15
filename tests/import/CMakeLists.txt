# The importers (import/): parsers on real and on broken input, and the end-to-end imports.
exomap_add_test(exomap_import_test
  SOURCES
    bag_reader_test.cc
    cdr_test.cc
    session_builder_test.cc
    topic_picking_test.cc
    mcap_bad_input_test.cc
  LIBS exomap_import yaml-cpp SQLite::SQLite3
  DATA_TESTS *RosbagTestBags.* RosbagTalker.*)  # rosbag2's own test bags in the real-data folder

# The bag tests need node and `npm ci --prefix tests/import/fixtures` besides the real data;
# they skip with a message otherwise.
exomap_add_test(exomap_import_rosbag2_test
  SOURCES
    file_sources_test.cc
    fixture_bags.cc
    rosbag2_import_test.cc
  LIBS exomap_import
  DATA_TESTS FramesImport.Kinect5AsTwoSessions TumRgbdImport.*
  FIXTURE_BAG_TESTS EurocImport.* Rosbag2Import.*)

# A real exomapd and the real CLI on the Kinect frames (tests/integration's DaemonProcess).
exomap_add_test(exomap_import_merge_test
  SOURCES fixture_bags.cc kinect5_merge_test.cc
  LIBS exomap_test_daemon exomap_client nlohmann_json::nlohmann_json
  DATA_TESTS Kinect5Merge.* FIXTURE_BAG_TESTS BundleImportCli.*)
add_dependencies(exomap_import_merge_test exomapd exomap)

# Not part of ctest: EXOMAP_BENCH_BAG=... build/bench/exomap_import_bench (docs/benchmarks.md).
exomap_add_benchmark(exomap_import_bench SOURCES import_bench.cc LIBS exomap_import)
