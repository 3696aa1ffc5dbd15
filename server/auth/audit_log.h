#pragma once
// The audit log (auth.audit_log): one line per admin action that changes the store
// (DeleteSession, Rollback, RemergeSession, RetrainVocabulary), allowed or denied, appended
// and flushed before the call returns:
//   2026-12-17T04:54:05.123Z rpc=Rollback arg="to_version=0" who="ops" role=admin
//       peer="ipv4:127.0.0.1:50312" status=OK message=""
// (one line). Client strings are truncated to 128 bytes and escaped (server/client_text.h).

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "core/common/status.h"
#include "server/auth/roles.h"

namespace exomap::server::auth {

struct AuditRecord {
  std::string rpc;       // short method name, e.g. "Rollback"
  std::string argument;  // the main argument, e.g. "session_id=..." (escaped here)
  std::string who;       // token or certificate NAME; empty (written "-") when unknown
  std::optional<Role> role;
  std::string peer;     // grpc::ServerContext::peer()
  grpc::Status status;  // how the call ended
};

// When the log is rotated: before a line would take the file past max_bytes, it is renamed
// PATH.1 (PATH.1 becomes PATH.2, and so on; the oldest beyond `keep` is deleted) and a new
// PATH is started. max_bytes 0: never (an outside logrotate moves it and sends SIGHUP).
struct AuditRotation {
  int64_t max_bytes = 16ll << 20;
  int keep = 5;  // rotated files kept besides PATH
};

class AuditLog {
 public:
  // Opens (creating) `path` for appending; its directory must exist.
  static core::StatusOr<std::unique_ptr<AuditLog>> Open(const std::string& path,
                                                        AuditRotation rotation = {});
  ~AuditLog();

  // Appends one line for `record` and flushes it, rotating first when the line would pass
  // max_bytes; a failed write or rotation is logged, not thrown, and never loses the line
  // (it goes to the file that stays open).
  void Write(const AuditRecord& record);

  // Opens PATH again (after an outside logrotate renamed it; SIGHUP). The old file stays in
  // use when PATH cannot be opened, and the error says why.
  core::Status Reopen();

  const std::string& path() const { return path_; }

 private:
  AuditLog() = default;
  // Renames PATH to PATH.1 (shifting the older ones) and opens a new PATH; mutex_ held.
  void RotateLocked();
  core::Status OpenLocked();

  std::string path_;
  AuditRotation rotation_;
  std::mutex mutex_;
  FILE* file_ = nullptr;
  int64_t bytes_ = 0;  // size of the open file
};

// The default audit log path beside the store: /var/lib/exomap/exomap.db gives
// /var/lib/exomap/exomap.audit.log.
std::string DefaultAuditLogPath(const std::string& store_path);

}  // namespace exomap::server::auth
