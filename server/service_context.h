#pragma once
// Shared state the RPC handlers work on, passed to each handler by reference.

#include <atomic>

#include "core/store/map_store.h"
#include "core/store/session_store.h"
#include "server/config.h"

namespace exomap::storage {
class SqliteStore;
}  // namespace exomap::storage

namespace exomap::server {

class CallSlots;
class FeaturePool;
class IdleWatchdog;
class MergeQueue;
class MergeJob;
class MapView;
namespace auth {
class Authorizer;
class AuditLog;
}  // namespace auth

struct ServiceContext {
  core::SessionStore* store = nullptr;  // not owned; outlives the server
  core::MapStore* maps = nullptr;       // not owned; the same SQLite store
  storage::SqliteStore* sqlite = nullptr;  // not owned; the same store, uploads are put through
  MergeQueue* merges = nullptr;         // not owned; merges run here, never on RPC threads
  MapView* map_view = nullptr;          // not owned; the snapshot queries are answered from
  MergeJob* merge_job = nullptr;        // not owned; touch only inside merges->RunExclusive
  FeaturePool* features = nullptr;      // not owned; null: the merge extracts every feature
  auth::Authorizer* auth = nullptr;     // not owned; null: every caller may call everything
  auth::AuditLog* audit = nullptr;      // not owned; null: admin actions are not recorded
  CallSlots* upload_slots = nullptr;    // not owned; null: no bound on uploads at once
  CallSlots* stream_slots = nullptr;    // not owned; null: no bound on long-lived streams
  IdleWatchdog* upload_watchdog = nullptr;  // not owned; null: uploads may wait for ever
  IdleWatchdog* track_watchdog = nullptr;   // not owned; null: TrackSession may wait for ever
  ServerConfig config;
  std::atomic<bool> shutting_down{false};  // set on SIGTERM: new uploads are refused
};

}  // namespace exomap::server
