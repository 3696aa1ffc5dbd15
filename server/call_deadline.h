#pragma once
// The caller's deadline, checked by the admin handlers right before they change the store:
// a caller told DEADLINE_EXCEEDED finds nothing changed.

#include <chrono>
#include <string>

#include "core/common/status.h"

namespace exomap::server {

// When the caller stops waiting (grpc::ServerContext::deadline()); max() when never.
using CallDeadline = std::chrono::system_clock::time_point;

// What a change still needs before the deadline: its commit, and the answer's way back
// (the daemon learns the deadline from the call's timeout when the call arrives, a network
// delay after the client set it).
constexpr std::chrono::milliseconds kDeadlineMargin(200);

// OK while `deadline` is more than kDeadlineMargin away; otherwise DEADLINE_EXCEEDED saying
// that `action` (e.g. "the rollback to version 3") was not applied.
inline core::Status CheckDeadline(CallDeadline deadline, const std::string& action) {
  if (deadline == CallDeadline::max() ||
      std::chrono::system_clock::now() + kDeadlineMargin < deadline) {
    return core::Status::Ok();
  }
  return core::Status(
      core::StatusCode::kDeadlineExceeded,
      "the call's deadline passed before " + action + " could be applied; nothing was changed");
}

}  // namespace exomap::server
