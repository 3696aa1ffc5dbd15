# exomap_proto: generated messages and gRPC stubs of exomap.v1, plus the standard health and
# reflection protocols for clients and tests.
set(EXOMAP_PROTOS
  exomap/v1/session.proto
  exomap/v1/session_service.proto
  exomap/v1/admin_service.proto
  exomap/v1/map_service.proto
  exomap/v1/navigation.proto
  exomap/v1/map_export.proto
  exomap/v1/localization.proto
  grpc/health/v1/health.proto
  grpc/reflection/v1alpha/reflection.proto
  grpc/reflection/v1/reflection.proto
)
set(gen_dir ${CMAKE_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${gen_dir})
get_target_property(grpc_cpp_plugin gRPC::grpc_cpp_plugin LOCATION)

set(generated)
foreach(proto ${EXOMAP_PROTOS})
  string(REGEX REPLACE "\\.proto$" "" stem ${proto})
  set(outs ${gen_dir}/${stem}.pb.cc ${gen_dir}/${stem}.pb.h
           ${gen_dir}/${stem}.grpc.pb.cc ${gen_dir}/${stem}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND protobuf::protoc
      --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
      --cpp_out=${gen_dir} --grpc_out=${gen_dir}
      --plugin=protoc-gen-grpc=${grpc_cpp_plugin}
      ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    COMMENT "protoc ${proto}")
  list(APPEND generated ${outs})
endforeach()

add_library(exomap_proto STATIC ${generated})
target_include_directories(exomap_proto PUBLIC ${gen_dir})
target_link_libraries(exomap_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
# Generated code is not ours to warn about.
target_compile_options(exomap_proto PRIVATE -w)
