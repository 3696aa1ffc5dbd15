# tests of client
exomap_add_test(bundle_test SOURCES bundle/bundle_test.cc bundle/bundle_writer_test.cc
  LIBS exomap_client)
exomap_add_test(eval_command_test SOURCES cli/eval_command_test.cc
  ${CMAKE_SOURCE_DIR}/client/cli/eval_command.cc ${CMAKE_SOURCE_DIR}/client/cli/session_output.cc
  LIBS exomap_client CLI11::CLI11)
# Runs the real exomap and exomapd (tests/integration's RunBinary).
exomap_add_test(cli_usage_test SOURCES cli/cli_usage_test.cc LIBS exomap_test_daemon)
target_compile_definitions(cli_usage_test PRIVATE EXOMAP_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_usage_test exomap exomapd)
# The real exomap against a real exomapd on a loopback port.
exomap_add_test(cli_daemon_test SOURCES cli/cli_daemon_test.cc LIBS exomap_test_daemon
  nlohmann_json::nlohmann_json)
add_dependencies(cli_daemon_test exomap exomapd)
