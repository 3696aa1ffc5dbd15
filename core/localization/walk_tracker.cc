#include "core/localization/walk_tracker.h"

#include <algorithm>

namespace exomap::core::localization {

WalkTracker::WalkTracker(LocalizeOptions options, int window)
    : options_(std::move(options)), capacity_(std::max(1, window)) {}

StatusOr<Localization> WalkTracker::Add(const QueryKeyframe& keyframe,
                                        const LocalizationIndex& index, const MapState& state,
                                        SessionStore& store) {
  const int sequence = static_cast<int>(next_sequence_);
  EXOMAP_RETURN_IF_ERROR(ValidateQueryKeyframe(keyframe, sequence));
  if (index.empty()) return FailedPrecondition("the map has no keyframe index yet");
  Entry entry;
  auto found = HypothesesOf(keyframe, sequence, index, state, store, options_, &entry.candidates);
  if (!found.ok()) return found.status();
  entry.hypotheses = std::move(*found);
  ++next_sequence_;
  window_.push_back(std::move(entry));
  while (static_cast<int>(window_.size()) > capacity_) window_.pop_front();

  std::vector<PoseHypothesis> all;
  int candidates = 0;
  for (const Entry& e : window_) {
    all.insert(all.end(), e.hypotheses.begin(), e.hypotheses.end());
    candidates += e.candidates;
  }
  return Conclude(all, static_cast<int>(window_.size()), candidates, keyframe.T_odom_base,
                  options_);
}

}  // namespace exomap::core::localization
