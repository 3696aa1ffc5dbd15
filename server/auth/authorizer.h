#pragma once
// The check every RPC passes before its handler runs: who is calling (bearer token or
// verified client certificate) and whether their role allows the method.

#include <grpcpp/grpcpp.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "core/common/status.h"
#include "server/auth/token_table.h"

namespace exomap::server::auth {

// The outcome of a check: OK, UNAUTHENTICATED or PERMISSION_DENIED with a message naming
// the role the method needs; `who` names the caller for the audit log.
struct Decision {
  grpc::Status status;
  std::string who;  // the token's or certificate's NAME; "anonymous" without auth
  std::optional<Role> role;
  bool allowed() const { return status.ok(); }
};

class Authorizer {
 public:
  // Without a tokens file every caller may call every method (the loopback default).
  Authorizer() = default;
  // Loads the tokens file; an unreadable file or a bad line is an error naming it.
  static core::StatusOr<std::unique_ptr<Authorizer>> FromFile(const std::string& tokens_file);

  // Re-reads the tokens file (on SIGHUP): on success later calls see only the new tokens;
  // on error the old ones stay in force and the error says why. Ok and a no-op without a
  // tokens file.
  core::Status Reload();

  // Decides a call of `method` (full name) carrying `authorization` metadata (its value,
  // e.g. "Bearer abc", when present) from a peer whose verified certificate has subject
  // CN `certificate_cn` (when present). A token, when sent, decides alone; an unknown one
  // is UNAUTHENTICATED even with a known certificate. Methods without a policy are denied.
  Decision Check(std::string_view method, std::optional<std::string_view> authorization,
                 std::optional<std::string_view> certificate_cn) const;

  bool enabled() const { return !tokens_file_.empty(); }
  // The tables in force (for tests and the start-up log).
  std::shared_ptr<const TokenTable> table() const;

 private:
  std::string tokens_file_;
  mutable std::mutex mutex_;
  std::shared_ptr<const TokenTable> table_;  // replaced whole by Reload
};

// Check() for a call being served: reads its authorization metadata and, when the peer
// sent a verified certificate, its subject CN. A null `authorizer` allows everything.
Decision AuthorizeCall(const Authorizer* authorizer, const grpc::ServerContext& rpc,
                       std::string_view method);

}  // namespace exomap::server::auth
