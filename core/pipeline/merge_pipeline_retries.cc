#include <spdlog/spdlog.h>

#include <algorithm>

#include "core/merge/keyframe_blobs.h"
#include "core/pipeline/merge_pipeline.h"

namespace exomap::core::pipeline {

bool RetryOptions::IsValid(std::string* error) const {
  if (max_automatic_retries < 0) {
    *error = "max_automatic_retries must be >= 0 (0: never retried automatically)";
    return false;
  }
  if (min_shared_keyframes < 1 || candidates < 1) {
    *error = "min_shared_keyframes and candidates must be at least 1";
    return false;
  }
  return true;
}

StatusOr<int> MergePipeline::KeyframesMatchedTo(const std::string& session_id,
                                                const std::string& merged_session,
                                                int candidates) const {
  StatusOr<SessionHeader> header = store_->GetSessionHeader(session_id);
  if (!header.ok()) return header.status();
  StatusOr<std::vector<merge::PendingKeyframe>> keyframes =
      merge::LoadBowVectors(*store_, *header, nullptr);
  if (!keyframes.ok()) return keyframes.status();
  int matched = 0;
  for (const merge::PendingKeyframe& kf : *keyframes) {
    StatusOr<std::vector<merge::MapCandidate>> found = merger_.QueryCandidates(kf.bow, candidates);
    if (!found.ok()) return found.status();
    const bool in_merged = std::any_of(found->begin(), found->end(), [&](const auto& c) {
      return c.session_id == merged_session;
    });
    if (in_merged) ++matched;
  }
  return matched;
}

std::vector<RetryDecision> MergePipeline::SessionsToRetry(
    const std::vector<SessionSummary>& rejected, const std::string& merged_session,
    const RetryOptions& options) const {
  std::vector<RetryDecision> out;
  for (const SessionSummary& session : rejected) {
    if (!session.retry_may_help || session.automatic_retries >= options.max_automatic_retries)
      continue;
    StatusOr<int> matched = KeyframesMatchedTo(session.id, merged_session, options.candidates);
    if (!matched.ok()) {
      spdlog::warn("rejected session {} not considered for a retry: {}", session.id,
                   matched.status().message());
      continue;
    }
    const int needed = static_cast<int>(
        std::min<int64_t>(options.min_shared_keyframes, std::max<int64_t>(1, session.keyframe_count)));
    if (*matched >= needed) out.push_back({session.id, *matched});
  }
  return out;
}

}  // namespace exomap::core::pipeline
