# exomap_import: reading real recordings (ROS 2 bags, TUM RGB-D, EuRoC, any SLAM's
# keyframes) and writing them as session bundles (docs/recordings.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(exomap_import STATIC
  bag_reader.cc
  cdr_reader.cc
  db3_reader.cc
  mcap_decompress.cc
  mcap_reader.cc
  ros_messages.cc
)
target_link_libraries(exomap_import PUBLIC exomap_core exomap_client
  PRIVATE SQLite::SQLite3 ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4 yaml-cpp)
target_sources(exomap_import PRIVATE
  frame_rectifier.cc
  gravity.cc
  image_conversion.cc
  keyframe_selection.cc
  labels.cc
  rosbag2_scan.cc
  rosbag2_source.cc
  session_builder.cc
  tf_buffer.cc
  topic_picking.cc
)
target_sources(exomap_import PRIVATE
  euroc_rig.cc
  euroc_source.cc
  file_frames.cc
  frames_source.cc
  tum_rgbd_source.cc
)
