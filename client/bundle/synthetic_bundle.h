#pragma once
// A small generator of valid test sessions: a few keyframes of a textured synthetic room,
// so that tests and the quickstart need no external data. (The realistic simulator is
// sim/.)

#include <cstdint>
#include <string>

#include "core/session/session.h"

namespace exomap::client {

struct SyntheticSessionOptions {
  int keyframes = 5;
  int width = 320;
  int height = 240;
  uint32_t seed = 1;  // same seed, same session, byte for byte
  std::string name = "synthetic walk";
  std::string id;  // empty: a UUID derived from the seed
};

// Returns a valid session (passes ValidateSession) walking along a textured room.
core::Session MakeSyntheticSession(const SyntheticSessionOptions& options);

}  // namespace exomap::client
