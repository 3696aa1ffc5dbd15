# The shipped systemd unit: sandboxed, and the store still writable.
add_test(NAME deploy_systemd_unit_sh COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_unit_test.sh
  ${CMAKE_SOURCE_DIR}/deploy/exomapd.service)
set_tests_properties(deploy_systemd_unit_sh PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
