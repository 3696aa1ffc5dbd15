#pragma once
// How the CLI prints sessions: aligned tables for people, JSON for scripts.

#include <nlohmann/json.hpp>
#include <ostream>
#include <vector>

#include "client/exomap_client.h"
#include "core/io/tum.h"
#include "core/session/session.h"
#include "core/store/session_store.h"

namespace exomap::client {

// The summary as a JSON object with the proto's field names.
nlohmann::json SummaryToJson(const core::SessionSummary& s);

// Vertices and edges as JSON arrays (poses as translation + quaternion xyzw).
nlohmann::json HeaderToJson(const core::SessionHeader& h);

// One line per session: seq, id, state, name, vertices, keyframes, size, uploaded at.
void PrintSessionTable(const std::vector<core::SessionSummary>& sessions, std::ostream& out);

// A multi-line description of one session (and its graph's size and labels, when given).
void PrintSessionDetails(const core::SessionSummary& s, const core::SessionHeader* header,
                         std::ostream& out);

// A trajectory as TUM poses, in the order given. A session without timestamps (every pose has
// the same time, usually 0) gets the keyframe index 0, 1, 2, ... as t, so that TUM readers,
// which need increasing times, take it and two exports of one session match pose for pose;
// *index_as_time says so. Other times are kept as they are.
std::vector<core::StampedPose> PosesForTum(const std::vector<TrajectoryPose>& trajectory,
                                           bool* index_as_time);

// "2026-12-12T10:00:00Z" for a Unix time in milliseconds.
std::string FormatTimeMs(int64_t unix_ms);

}  // namespace exomap::client
