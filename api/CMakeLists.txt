# exomap_convert: proto <-> core conversion, shared by the daemon and the client library.
add_library(exomap_convert STATIC session_convert.cc navigation_convert.cc
  localization_convert.cc)
target_link_libraries(exomap_convert PUBLIC exomap_core exomap_proto)
