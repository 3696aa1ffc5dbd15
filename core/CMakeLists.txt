# exomap_core: the algorithms on plain data. Never gRPC, protobuf or SQLite.
add_library(exomap_core STATIC
  common/blob_header.cc
  common/file_bytes.cc
  common/host_port.cc
  common/parallel.cc
  common/status.cc
  common/union_find.cc
  common/uuid.cc
  store/cloud_blob.cc
  store/session_store.cc
)
target_link_libraries(exomap_core PUBLIC
  Eigen3::Eigen ${OpenCV_LIBS} octomap Ceres::ceres exomap_ompl spdlog::spdlog Threads::Threads)

# Each stage lists its own sources in its folder's CMakeLists.txt.
add_subdirectory(session)
add_subdirectory(io)
add_subdirectory(recognition)
add_subdirectory(registration)
add_subdirectory(pose_graph)
add_subdirectory(eval)
add_subdirectory(merge)
add_subdirectory(terrain)
add_subdirectory(change)
add_subdirectory(planning)
add_subdirectory(pipeline)
add_subdirectory(localization)
