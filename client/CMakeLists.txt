# exomap_client: session bundles on disk and the C++ client library; `exomap` is the CLI.
add_library(exomap_client STATIC exomap_client.cc navigation_client.cc exomap_client_maps.cc
  localization_client.cc connection.cc)
target_link_libraries(exomap_client PUBLIC
  exomap_core exomap_proto exomap_api gRPC::grpc++ yaml-cpp nlohmann_json::nlohmann_json)
add_subdirectory(bundle)
add_subdirectory(cli)
add_subdirectory(examples)
