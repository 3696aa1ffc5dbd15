#pragma once
// The audit log (auth.audit_log): one line per admin action that changes the store
// (DeleteSession, Rollback, RemergeSession, RetrainVocabulary), allowed or denied, appended
// and flushed before the call returns:
//   2026-12-17T04:54:05.123Z rpc=Rollback arg="to_version=0" who="ops" role=admin
//       peer="ipv4:127.0.0.1:50312" status=OK message=""
// (one line). Client strings are truncated to 128 bytes and escaped (server/client_text.h).

#include <grpcpp/grpcpp.h>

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

class AuditLog {
 public:
  // Opens (creating) `path` for appending; its directory must exist.
  static core::StatusOr<std::unique_ptr<AuditLog>> Open(const std::string& path);
  ~AuditLog();

  // Appends one line for `record` and flushes it; a failed write is logged, not thrown.
  void Write(const AuditRecord& record);

  const std::string& path() const { return path_; }

 private:
  AuditLog() = default;
  std::string path_;
  std::mutex mutex_;
  FILE* file_ = nullptr;
};

// The default audit log path beside the store: /var/lib/exomap/exomap.db gives
// /var/lib/exomap/exomap.audit.log.
std::string DefaultAuditLogPath(const std::string& store_path);

}  // namespace exomap::server::auth
