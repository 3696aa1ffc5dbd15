# exomap_server: the daemon's services, handlers and config; exomapd is main.cc only.
add_library(exomap_server STATIC
  call_slots.cc
  config.cc
  grpc_status.cc
  server.cc
  services.cc
  merge_job.cc
  background_priority.cc
  feature_pool.cc
  idle_watchdog.cc
  memory_release.cc
  merge_queue.cc
  handlers/map_handlers.cc
  handlers/navigation_handlers.cc
  handlers/localization_handlers.cc
  handlers/watch_map_handler.cc
  handlers/elevation_map_handler.cc
  map_view.cc
  snapshot_loader.cc
  place_labels.cc
  handlers/session_handlers.cc
  handlers/upload_session_handler.cc
  upload_spool.cc
  handlers/version_handlers.cc
  handlers/map_export_handlers.cc
  client_text.cc
  json_log_format.cc
  parse_error_interceptor.cc
  reflection_v1.cc
  session_id.cc
  store_lock.cc
  auth/roles.cc
  auth/token_table.cc
  auth/method_policy.cc
  auth/authorizer.cc
  auth/audit_log.cc
)
target_link_libraries(exomap_server PUBLIC
  exomap_core exomap_storage exomap_proto exomap_api
  gRPC::grpc++ gRPC::grpc++_reflection yaml-cpp spdlog::spdlog OpenSSL::Crypto)

# jemalloc as the daemon's allocator: OctoMap allocates every octree node on its own, and
# glibc's malloc kept the freed nodes of each merge's octree copies (RSS 1.1 GB after ten
# walks against 0.4 GB of live data); jemalloc returns them (docs/benchmarks.md).
find_library(JEMALLOC_LIBRARY NAMES jemalloc REQUIRED)
add_executable(exomapd main.cc)
target_link_libraries(exomapd PRIVATE exomap_server CLI11::CLI11 ${JEMALLOC_LIBRARY})
target_compile_definitions(exomapd PRIVATE EXOMAP_VERSION="${PROJECT_VERSION}")
