#pragma once
// Tracking a walk in the lifelong map (MapService.TrackSession): keyframes arrive one by one
// with their odometry poses; each is registered against the map and its hypotheses fused
// with those of the last few keyframes, so T_map_odom firms up as the walk goes on and one
// bad keyframe cannot move it.

#include <cstdint>
#include <deque>
#include <vector>

#include "core/localization/localizer.h"

namespace exomap::core::localization {

class WalkTracker {
 public:
  // Fuses over the newest `window` keyframes (at least 1).
  explicit WalkTracker(LocalizeOptions options, int window = 10);

  // Registers `keyframe` (T_odom_base set) against the map of `state` and returns the
  // answer fused over the window; its matches' query_index is the keyframe's position in
  // the stream (0, 1, ...). Bad input is InvalidArgument and leaves the tracker unchanged.
  StatusOr<Localization> Add(const QueryKeyframe& keyframe, const LocalizationIndex& index,
                             const MapState& state, SessionStore& store);

  // Keyframes added so far, and how many the last answer was fused from.
  int64_t keyframes() const { return next_sequence_; }
  int window_size() const { return static_cast<int>(window_.size()); }

 private:
  struct Entry {
    std::vector<PoseHypothesis> hypotheses;
    int candidates = 0;
  };

  LocalizeOptions options_;
  int capacity_;
  std::deque<Entry> window_;  // oldest first
  int64_t next_sequence_ = 0;
};

}  // namespace exomap::core::localization
