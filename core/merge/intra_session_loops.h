#pragma once
// Stage 2b of a merge: loop proposals within the merged session. Each keyframe's BoW vector
// is queried against the session's own earlier keyframes (temporal neighbours skipped), the
// top candidates registered by the same SIFT + PnP path as inter-session candidates, and the
// best accepted registration per keyframe kept as a loop edge.

#include <map>
#include <vector>

#include "core/merge/map_merger.h"

namespace exomap::core::merge {

// Cumulative path length (metres along the uploaded poses T_m_b, in vertex order) at each
// vertex, by vertex id.
std::map<int64_t, double> PathLengths(const SessionHeader& session);

// Loop edges (both ends in `session`, from the earlier keyframe to the later one) for the
// pending keyframes, in their order; empty when options.loops.enabled is false. Counts and
// times go to the loop fields of *diagnostics. InvalidArgument for bad loop options.
StatusOr<std::vector<InterSessionEdge>> FindIntraSessionLoops(
    SessionStore& store, const SessionHeader& session, const std::vector<PendingKeyframe>& pending,
    uint32_t num_words, const MergeOptions& options, MergeDiagnostics* diagnostics,
    const ProgressCallback& progress);

}  // namespace exomap::core::merge
