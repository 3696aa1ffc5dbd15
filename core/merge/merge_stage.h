#pragma once
// The stages a session's merge passes through, in order, as WatchSession reports them, and
// what happened to the head map when it changed (WatchMap). Names are the lower-case words
// logs, the CLI and its --json output print.

namespace exomap::core::merge {

// Where a session's merge stands. The merger reports kFeatures to kOptimisation (and kDone
// at its end); the merge pipeline adds kChange; the daemon adds kQueued, kCommit and the
// final kDone.
enum class MergeStage {
  kQueued,        // waiting for the merge worker
  kFeatures,      // ORB, SIFT and BoW of each keyframe
  kLoops,         // intra-session loop closures
  kRegistration,  // place recognition and registration against the map
  kOptimisation,  // the merged pose graph
  kChange,        // octree, change detection, terrain and roadmap of the new version
  kCommit,        // the new version written to the store
  kDone,          // the merge has ended (see the session's state)
};

// "queued", "features", "loops", "registration", "optimisation", "change", "commit", "done".
const char* MergeStageName(MergeStage stage);

// Why the head map version changed (or, for kCurrent, what it is when a watch starts).
enum class MapEventKind {
  kCurrent,     // the first event of a watch from sequence 0: the head as it is now
  kLoaded,      // the daemon started on a stored version
  kMerged,      // a merge committed a new version
  kRolledBack,  // an administrator made an earlier version head
};

// "current", "loaded", "merged", "rolled_back".
const char* MapEventKindName(MapEventKind kind);

}  // namespace exomap::core::merge
