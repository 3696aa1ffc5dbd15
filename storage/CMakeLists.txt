# exomap_storage: the SQLite implementation of core's SessionStore and MapStore. Never gRPC.
add_library(exomap_storage STATIC
  blob_cache.cc
  blob_codec.cc
  blob_rows.cc
  map_blob_rows.cc
  map_rows.cc
  migrations.cc
  prepared_keyframe.cc
  row_codec.cc
  session_digest.cc
  session_rows.cc
  sqlite_db.cc
  sqlite_store.cc
  submap_rows.cc
  version_blob_rows.cc
  version_history.cc
)
target_link_libraries(exomap_storage PUBLIC exomap_core SQLite::SQLite3 OpenSSL::Crypto ZLIB::ZLIB)
