#include "core/merge/merge_stage.h"

namespace exomap::core::merge {

const char* MergeStageName(MergeStage stage) {
  switch (stage) {
    case MergeStage::kQueued: return "queued";
    case MergeStage::kFeatures: return "features";
    case MergeStage::kLoops: return "loops";
    case MergeStage::kRegistration: return "registration";
    case MergeStage::kOptimisation: return "optimisation";
    case MergeStage::kChange: return "change";
    case MergeStage::kCommit: return "commit";
    case MergeStage::kDone: return "done";
  }
  return "unknown";
}

const char* MapEventKindName(MapEventKind kind) {
  switch (kind) {
    case MapEventKind::kCurrent: return "current";
    case MapEventKind::kLoaded: return "loaded";
    case MapEventKind::kMerged: return "merged";
    case MapEventKind::kRolledBack: return "rolled_back";
  }
  return "unknown";
}

}  // namespace exomap::core::merge
