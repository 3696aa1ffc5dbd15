#pragma once
// When a merge the map could not yet explain is tried again by itself: a session refused by
// the merge's own checks (an implausible move, a failed optimisation) may merge once a later
// walk has covered the same places, so exomapd retries it after such a walk merges, up to a
// budget per session. Sessions refused for bad input are never retried automatically.

#include <string>

namespace exomap::core::pipeline {

struct RetryOptions {
  int max_automatic_retries = 3;  // per session; 0: never retried automatically
  // A rejected session is retried after a merge when at least this many of its keyframes
  // (all of them, for a shorter session) have a keyframe of the newly merged session among
  // their `candidates` best BoW matches in the map.
  int min_shared_keyframes = 3;
  int candidates = 5;

  // False, with the reason in `error`, for a negative budget or a non-positive threshold.
  bool IsValid(std::string* error) const;
};

// A rejected session to retry, and why.
struct RetryDecision {
  std::string session_id;
  int shared_keyframes = 0;  // its keyframes matched to the newly merged session
};

}  // namespace exomap::core::pipeline
