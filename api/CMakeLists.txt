# exomap_api: the proto boundary. Every exomap.v1 <-> core conversion lives here, shared by
# the daemon (server/) and the client library (client/) so both sides convert the same way.
# Depends on core and the generated messages only, never on server/ or client/.
add_library(exomap_api STATIC session_convert.cc navigation_convert.cc
  localization_convert.cc grpc_status.cc event_convert.cc
  plan.cc map_convert.cc)
target_link_libraries(exomap_api PUBLIC exomap_core exomap_proto)
