#pragma once
// Who may call what: one entry per RPC that exomapd serves, by full gRPC method name
// ("/exomap.v1.AdminService/Rollback"). tests/server/auth_test.cc fails when a method of
// any service in proto/ has no entry here, so no RPC can be left out.

#include <string_view>
#include <vector>

#include "server/auth/roles.h"

namespace exomap::server::auth {

struct MethodPolicy {
  std::string_view method;   // "/package.Service/Method"
  bool open = false;         // callable without a token (health checks)
  Role role = Role::kAdmin;  // the role it needs; admin may call everything
};

// Every method's policy, one entry each.
const std::vector<MethodPolicy>& MethodPolicies();

// The policy of `method`, or nullptr for a method with none (callers deny those).
const MethodPolicy* FindMethodPolicy(std::string_view method);

// True when a caller holding `held` may call a method needing `needed`.
bool RoleAllows(Role held, Role needed);

// "Rollback" from "/exomap.v1.AdminService/Rollback".
std::string_view ShortMethodName(std::string_view method);

}  // namespace exomap::server::auth
