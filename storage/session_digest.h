#pragma once
// A content digest of an upload: equal digests mean identical sessions.

#include <cstdint>
#include <memory>
#include <string>

#include "core/session/session.h"

namespace exomap::storage {

// Returns the hex SHA-256 of a canonical serialisation of the session (header fields in a
// fixed order, keyframes sorted by vertex id); independent of keyframe arrival order.
std::string SessionDigest(const core::Session& session);

// SessionDigest of a session fed one keyframe at a time, for uploads too big to hold: the
// same digest when the `keyframe_count` keyframes are added in ascending vertex id order.
class SessionDigester {
 public:
  SessionDigester(const core::SessionHeader& header, uint64_t keyframe_count);
  ~SessionDigester();
  void Add(const core::Keyframe& keyframe);
  // The hex digest; empty if OpenSSL failed. Call once, after the last Add.
  std::string Finish();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exomap::storage
