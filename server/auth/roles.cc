#include "server/auth/roles.h"

namespace exomap::server::auth {

const char* RoleName(Role role) {
  switch (role) {
    case Role::kController:
      return "controller";
    case Role::kUploader:
      return "uploader";
    case Role::kAdmin:
      return "admin";
  }
  return "unknown";
}

std::optional<Role> ParseRole(const std::string& name) {
  for (Role role : {Role::kController, Role::kUploader, Role::kAdmin}) {
    if (name == RoleName(role)) return role;
  }
  return std::nullopt;
}

}  // namespace exomap::server::auth
