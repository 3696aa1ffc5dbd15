#pragma once
// exomapd as an object: opens the store, serves the API, shuts down cleanly.

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "core/common/status.h"
#include "server/config.h"
#include "server/service_context.h"
#include "server/store_lock.h"
#include "storage/sqlite_store.h"

namespace exomap::server {

class CallSlots;
class IdleWatchdog;
class SessionServiceImpl;
class AdminServiceImpl;
class MapServiceImpl;
class ReflectionV1Service;
class MergeJob;
class MergeQueue;
class MapView;
namespace auth {
class Authorizer;
class AuditLog;
}  // namespace auth

class ExomapServer {
 public:
  // Opens the store and starts listening. The returned server is serving.
  static core::StatusOr<std::unique_ptr<ExomapServer>> Start(const ServerConfig& config);
  ~ExomapServer();

  // The address actually bound, e.g. "127.0.0.1:41234" (the port resolved when 0 was asked).
  const std::string& address() const { return address_; }

  // Stops accepting new work, gives in-flight RPCs the configured grace period, then
  // cancels the rest (a cancelled upload stores nothing), stops the merge worker at its
  // next stage boundary (an unfinished merge is redone at the next start) and closes the
  // store.
  void Shutdown();

  // Blocks until Shutdown() has completed.
  void Wait();

  // Re-reads auth.tokens_file and reopens the audit log (SIGHUP): new tokens work and
  // removed ones fail from the next call on. A bad file keeps the tokens in force; the
  // error says why. Logs either outcome.
  core::Status ReloadTokens();

 private:
  ExomapServer();
  // Sessions an earlier exomapd left merging (it crashed or was killed mid-merge) go back to
  // received, or after kMaxInterruptedMerges such starts in a row to rejected.
  core::Status RecoverInterruptedMerges();
  // Queues every stored session waiting for its merge (state received), in upload order.
  core::Status QueueUnmergedSessions();
  // Loads the tokens file and opens the audit log, as the config says.
  core::Status StartAuth();

  std::unique_ptr<StoreLock> store_lock_;  // first: released after the store is closed
  std::unique_ptr<storage::SqliteStore> store_;
  std::unique_ptr<MapView> map_view_;
  std::unique_ptr<auth::Authorizer> authorizer_;
  std::unique_ptr<auth::AuditLog> audit_log_;
  ServiceContext ctx_;
  std::unique_ptr<SessionServiceImpl> session_service_;
  std::unique_ptr<AdminServiceImpl> admin_service_;
  std::unique_ptr<MapServiceImpl> map_service_;
  std::unique_ptr<ReflectionV1Service> reflection_v1_;
  std::unique_ptr<MergeJob> merge_job_;
  std::unique_ptr<MergeQueue> merge_queue_;
  std::unique_ptr<FeaturePool> feature_pool_;  // before grpc_server_: uploads use it
  std::unique_ptr<CallSlots> upload_slots_;    // before grpc_server_: calls hold slots
  std::unique_ptr<CallSlots> stream_slots_;
  std::unique_ptr<IdleWatchdog> upload_watchdog_;  // before grpc_server_: uploads use it
  std::unique_ptr<IdleWatchdog> track_watchdog_;   // before grpc_server_: TrackSession uses it
  std::unique_ptr<grpc::Server> grpc_server_;
  std::string address_;
};

}  // namespace exomap::server
