# Example programs of the client library (built with the project, installed nowhere).
add_executable(exomap-follow-path follow_path.cc)
target_link_libraries(exomap-follow-path PRIVATE exomap_client CLI11::CLI11)
