#pragma once
// The roles a caller can hold (docs/operations.md, "Security"): what each may call is in
// method_policy.cc, the one table of who may call what.

#include <optional>
#include <string>

namespace exomap::server::auth {

enum class Role { kController, kUploader, kAdmin };

// "controller", "uploader", "admin".
const char* RoleName(Role role);

// The role named `name` (exactly as RoleName writes it); nullopt for anything else.
std::optional<Role> ParseRole(const std::string& name);

}  // namespace exomap::server::auth
