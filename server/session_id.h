#pragma once
// Session ids as the server takes them from clients: one spelling per session.

#include <grpcpp/support/status.h>

#include <string>
#include <string_view>

namespace exomap::server {

// `id` with ASCII letters lower-cased: the same UUID written in upper and lower case names
// one session. Uploads store this form; every request naming a session looks it up.
std::string NormalizedSessionId(std::string_view id);

// The session a request names (its field `field`, e.g. "id" or "session_id"), normalised;
// INVALID_ARGUMENT, quoting what was sent bounded and escaped, when it is empty or not a
// UUID. Nothing that is not a UUID reaches the store or the log.
grpc::Status SessionIdOfRequest(const std::string& sent, const char* field, std::string* id);

}  // namespace exomap::server
