# libFuzzer targets for the parsers that read what a client or a file sends (docs/fuzzing.md).
# Built only with -DEXOMAP_FUZZ=ON and clang, in a build dir of their own (deploy/fuzz.sh):
# the project's libraries pull in OpenCV, Ceres, OMPL, gRPC and SQLite, so instead of
# instrumenting them whole, the few sources the parsers need are compiled here, into
# exomap_fuzz_parsers, with -fsanitize=fuzzer-no-link,address,undefined. System libraries
# (OpenCV, yaml-cpp, protobuf, zlib) stay uninstrumented; ASan still sees their heap.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "EXOMAP_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(EXOMAP_FUZZ_SANITIZERS address,undefined)
set(lib_flags -fsanitize=fuzzer-no-link,${EXOMAP_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g)
set(target_flags -fsanitize=fuzzer,${EXOMAP_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined)

# The two protos the upload decoder reads, generated here (messages only, no gRPC stubs).
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${gen_dir}/exomap/v1)
set(proto_srcs)
foreach(stem session session_service)
  set(outs ${gen_dir}/exomap/v1/${stem}.pb.cc ${gen_dir}/exomap/v1/${stem}.pb.h)
  add_custom_command(OUTPUT ${outs}
    COMMAND protobuf::protoc --proto_path=${CMAKE_SOURCE_DIR}/proto --cpp_out=${gen_dir}
      ${CMAKE_SOURCE_DIR}/proto/exomap/v1/${stem}.proto
    DEPENDS ${CMAKE_SOURCE_DIR}/proto/exomap/v1/${stem}.proto
    COMMENT "protoc ${stem}.proto (fuzz)")
  list(APPEND proto_srcs ${outs})
endforeach()

set(src ${CMAKE_SOURCE_DIR})
add_library(exomap_fuzz_parsers STATIC
  ${src}/core/common/blob_header.cc
  ${src}/core/common/status.cc
  ${src}/core/common/uuid.cc
  ${src}/core/session/session.cc
  ${src}/core/session/session_validation.cc
  ${src}/core/io/g2o.cc
  ${src}/core/io/ply.cc
  ${src}/core/io/pcd.cc
  ${src}/core/recognition/bow_vector.cc
  ${src}/core/recognition/byte_io.cc
  ${src}/core/recognition/dbow2_yaml.cc
  ${src}/core/recognition/vocabulary.cc
  ${src}/client/bundle/bundle_csv.cc
  ${src}/client/bundle/bundle_files.cc
  ${src}/client/bundle/bundle_reader.cc
  ${src}/client/bundle/bundle_writer.cc
  ${src}/client/bundle/bundle_yaml.cc
  ${src}/client/bundle/synthetic_bundle.cc
  ${src}/api/session_convert.cc
  ${src}/server/session_id.cc
  ${src}/server/client_text.cc
  ${proto_srcs}
  bundle_parts.cc
)
target_include_directories(exomap_fuzz_parsers PUBLIC ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(exomap_fuzz_parsers PRIVATE ${lib_flags})
set_source_files_properties(${proto_srcs} PROPERTIES COMPILE_OPTIONS -w)
target_link_libraries(exomap_fuzz_parsers PUBLIC Eigen3::Eigen opencv_core opencv_imgcodecs
  opencv_imgproc yaml-cpp protobuf::libprotobuf gRPC::grpc++ ZLIB::ZLIB Threads::Threads)

# One fuzzer per parser: fuzz_<name> from <name>_fuzzer.cc.
set(EXOMAP_FUZZERS bundle ply pcd g2o vocabulary dbow2_yaml upload_request)
foreach(name ${EXOMAP_FUZZERS})
  add_executable(fuzz_${name} ${name}_fuzzer.cc)
  target_compile_options(fuzz_${name} PRIVATE ${lib_flags})
  target_link_options(fuzz_${name} PRIVATE ${target_flags})
  target_link_libraries(fuzz_${name} PRIVATE exomap_fuzz_parsers)
endforeach()

# Writes every fuzzer's seed corpus with the project's own writers (no fuzzing main).
add_executable(fuzz_seeds make_seeds.cc)
target_compile_options(fuzz_seeds PRIVATE -fsanitize=${EXOMAP_FUZZ_SANITIZERS})
target_link_options(fuzz_seeds PRIVATE -fsanitize=${EXOMAP_FUZZ_SANITIZERS})
target_link_libraries(fuzz_seeds PRIVATE exomap_fuzz_parsers)
# fuzz_seeds links the fuzzer-no-link objects without libFuzzer: give it the coverage hooks' home.
target_link_options(fuzz_seeds PRIVATE -fsanitize=fuzzer-no-link)
add_custom_target(exomap_fuzzers DEPENDS fuzz_seeds)
foreach(name ${EXOMAP_FUZZERS})
  add_dependencies(exomap_fuzzers fuzz_${name})
endforeach()
