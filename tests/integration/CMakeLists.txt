# Integration tests: a real exomapd (build/bin/exomapd) on a loopback port, the real CLI.
add_library(exomap_test_daemon STATIC daemon_process.cc)
target_compile_definitions(exomap_test_daemon PRIVATE EXOMAP_BINARY_DIR="${CMAKE_BINARY_DIR}")

set(daemon_test_libs exomap_test_daemon exomap_client exomap_storage nlohmann_json::nlohmann_json)
exomap_add_test(integration_daemon_test SOURCES daemon_test.cc LIBS ${daemon_test_libs})
exomap_add_test(integration_crash_test SOURCES crash_test.cc LIBS ${daemon_test_libs})
exomap_add_test(integration_malformed_upload_test SOURCES malformed_upload_test.cc
  LIBS ${daemon_test_libs})
exomap_add_test(integration_versions_test SOURCES versions_test.cc seeded_store.cc LIBS ${daemon_test_libs})
exomap_add_test(integration_planning_demo_test SOURCES planning_demo_test.cc LIBS ${daemon_test_libs})
exomap_add_test(integration_localize_test SOURCES localize_test.cc map_truth.cc
  LIBS ${daemon_test_libs})
exomap_add_test(integration_cli_tools_test SOURCES cli_tools_test.cc LIBS ${daemon_test_libs})
exomap_add_test(integration_localize_euroc_test SOURCES localize_euroc_test.cc map_truth.cc
  LIBS ${daemon_test_libs} DATA_TESTS *)
exomap_add_test(integration_merge_retries_test SOURCES merge_retries_test.cc
  LIBS ${daemon_test_libs} exomap_sim)
foreach(t integration_merge_retries_test integration_daemon_test integration_crash_test integration_malformed_upload_test
    integration_versions_test integration_planning_demo_test integration_localize_test
    integration_localize_euroc_test integration_cli_tools_test)
  add_dependencies(${t} exomapd exomap)
endforeach()
add_dependencies(integration_planning_demo_test exomap-sim)
add_dependencies(integration_localize_test exomap-sim)
