#include "server/session_id.h"

#include "core/session/session_validation.h"
#include "server/client_text.h"

namespace exomap::server {

std::string NormalizedSessionId(std::string_view id) {
  std::string out(id);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

grpc::Status SessionIdOfRequest(const std::string& sent, const char* field, std::string* id) {
  if (sent.empty()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        std::string(field) + " is empty: name the session by its UUID");
  }
  std::string normalized = NormalizedSessionId(sent);
  if (!core::IsUuid(normalized)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        std::string(field) + " '" + ClientText(sent, 64) +
                            "' is not a session id (a UUID: 8-4-4-4-12 hexadecimal digits)");
  }
  *id = std::move(normalized);
  return grpc::Status::OK;
}

}  // namespace exomap::server
