exomap_add_test(server_config_test SOURCES config_test.cc LIBS exomap_server)
exomap_add_test(server_json_log_format_test SOURCES json_log_format_test.cc
  LIBS exomap_server nlohmann_json::nlohmann_json)
exomap_add_test(server_session_convert_test SOURCES convert/session_convert_test.cc
  LIBS exomap_api exomap_client)
exomap_add_test(server_navigation_service_test SOURCES navigation_service_test.cc
  LIBS exomap_server exomap_client)
exomap_add_test(server_place_labels_test SOURCES place_labels_test.cc LIBS exomap_server)
exomap_add_test(server_navigation_convert_test SOURCES convert/navigation_convert_test.cc
  LIBS exomap_api)
exomap_add_test(api_grpc_status_test SOURCES convert/grpc_status_test.cc LIBS exomap_api)
exomap_add_test(server_merge_queue_test SOURCES merge_queue_test.cc LIBS exomap_server)
exomap_add_test(server_merge_retries_test SOURCES merge_retries_test.cc
  LIBS exomap_server exomap_storage exomap_sim)
exomap_add_test(server_session_service_test SOURCES session_service_test.cc
  LIBS exomap_server exomap_client)

# The auth unit tests check the policy table against every service method in proto/, read
# from a descriptor set protoc makes of all of proto/**/*.proto.
file(GLOB_RECURSE exomap_all_protos CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/proto/*.proto)
set(exomap_proto_descriptors ${CMAKE_CURRENT_BINARY_DIR}/all_protos.desc)
add_custom_command(OUTPUT ${exomap_proto_descriptors}
  COMMAND protobuf::protoc --proto_path=${CMAKE_SOURCE_DIR}/proto
    --descriptor_set_out=${exomap_proto_descriptors} ${exomap_all_protos}
  DEPENDS ${exomap_all_protos}
  COMMENT "protoc: descriptor set of proto/ for the policy table test")
add_custom_target(server_auth_test_descriptors DEPENDS ${exomap_proto_descriptors})
exomap_add_test(server_auth_test SOURCES auth_test.cc LIBS exomap_server)
target_compile_definitions(server_auth_test PRIVATE
  EXOMAP_PROTO_DESCRIPTORS="${exomap_proto_descriptors}")
add_dependencies(server_auth_test server_auth_test_descriptors)

# TLS and roles against a real exomapd with the stock Python grpcio client (Debian's
# python3-grpcio, python3-protobuf; deploy/install-deps.sh installs them). /usr/bin/python3
# explicitly: a python3 earlier on PATH (pyenv, venv) may not have Debian's modules.
add_test(NAME server_security_py COMMAND /usr/bin/python3 -u
  ${CMAKE_CURRENT_SOURCE_DIR}/security_test.py -v)
set_tests_properties(server_security_py PROPERTIES TIMEOUT 900 ENVIRONMENT
  "EXOMAPD=$<TARGET_FILE:exomapd>;EXOMAP_CLI=$<TARGET_FILE:exomap>;EXOMAP_PROTO_DIR=${CMAKE_SOURCE_DIR}/proto;EXOMAP_PY_GEN_DIR=${CMAKE_CURRENT_BINARY_DIR}/security_py_gen")

# Bounds on calls at once and on idle uploads, against a real exomapd with the stock Python
# grpcio client (the daemon helpers come from security_test.py).
add_test(NAME server_call_limits_py COMMAND /usr/bin/python3 -u
  ${CMAKE_CURRENT_SOURCE_DIR}/call_limits_test.py -v)
set_tests_properties(server_call_limits_py PROPERTIES TIMEOUT 600 ENVIRONMENT
  "EXOMAPD=$<TARGET_FILE:exomapd>;EXOMAP_PROTO_DIR=${CMAKE_SOURCE_DIR}/proto;EXOMAP_PY_GEN_DIR=${CMAKE_CURRENT_BINARY_DIR}/call_limits_py_gen")
exomap_add_test(server_admin_deadline_test SOURCES admin_deadline_test.cc LIBS exomap_server)
exomap_add_test(server_upload_spool_test SOURCES upload_spool_test.cc LIBS exomap_server)

# The Python client (client/python), pip-installed offline into a temporary venv, against a
# real exomapd: same path as `exomap plan --json`. Exit code 77 (skipped) only without
# python3-grpcio.
add_test(NAME server_python_client_py COMMAND /usr/bin/python3 -u
  ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py -v)
set_tests_properties(server_python_client_py PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77
  ENVIRONMENT "EXOMAPD=$<TARGET_FILE:exomapd>;EXOMAP_CLI=$<TARGET_FILE:exomap>;EXOMAP_SIM=$<TARGET_FILE:exomap-sim>;EXOMAP_PY_CLIENT_DIR=${CMAKE_SOURCE_DIR}/client/python")
