#include "client/cli/session_output.h"

#include <ctime>
#include <iomanip>
#include <map>
#include <sstream>

namespace exomap::client {
namespace {

std::string HumanBytes(int64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024 && unit < 4) {
    value /= 1024;
    ++unit;
  }
  std::ostringstream out;
  out << std::fixed << std::setprecision(unit == 0 ? 0 : 1) << value << " " << units[unit];
  return out.str();
}

nlohmann::json PoseToJson(const core::Pose& p) {
  return {{"translation", {p.translation.x(), p.translation.y(), p.translation.z()}},
          {"rotation_xyzw", {p.rotation.x(), p.rotation.y(), p.rotation.z(), p.rotation.w()}}};
}

// What a person can do about a session that is not in the map, one line; empty otherwise.
std::string WhatToDo(const core::SessionSummary& s) {
  const std::string remerge = "exomap sessions remerge " + s.id;
  if (s.state == core::SessionState::kRejected && s.retry_may_help) {
    if (s.automatic_retries_left > 0) {
      return "the map could not yet explain this walk: exomapd merges it again by itself when "
             "a later walk of the same places merges (" +
             std::to_string(s.automatic_retries_left) +
             " automatic retries left); to try now: " + remerge;
    }
    return "the map could not yet explain this walk and no automatic retry is left: upload a "
           "walk that covers this session's places and the map's, then run " + remerge;
  }
  if (s.state == core::SessionState::kRejected) {
    return "refused for what it holds (see the reason): fix the recording and upload it under a "
           "new id, or delete it; once the cause is gone elsewhere (a crash): " + remerge;
  }
  if (s.state == core::SessionState::kDisconnected) {
    return "kept, but linked to nothing in the map: it is linked by itself when a walk that "
           "covers both its places and the map's merges (no remerge needed)";
  }
  if (s.state == core::SessionState::kRolledBack) {
    return "left out by a rollback: " + remerge + " merges it into the head again";
  }
  return "";
}

}  // namespace

std::string FormatTimeMs(int64_t unix_ms) {
  std::time_t seconds = static_cast<std::time_t>(unix_ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

nlohmann::json SummaryToJson(const core::SessionSummary& s) {
  return {{"id", s.id},
          {"name", s.name},
          {"device", s.device},
          {"started_at_ms", s.started_at_ms},
          {"uploaded_at_ms", s.uploaded_at_ms},
          {"state", core::SessionStateName(s.state)},
          {"reason", s.reason},
          {"vertex_count", s.vertex_count},
          {"edge_count", s.edge_count},
          {"keyframe_count", s.keyframe_count},
          {"blob_bytes", s.blob_bytes},
          {"content_digest", s.content_digest},
          {"upload_seq", s.upload_seq},
          {"retry_may_help", s.retry_may_help},
          {"automatic_retries", s.automatic_retries},
          {"automatic_retries_left", s.automatic_retries_left},
          {"what_to_do", WhatToDo(s)}};
}


nlohmann::json HeaderToJson(const core::SessionHeader& h) {
  nlohmann::json vertices = nlohmann::json::array();
  for (const core::Vertex& v : h.vertices) {
    vertices.push_back(
        {{"id", v.id}, {"timestamp", v.timestamp}, {"label", v.label}, {"t_m_b", PoseToJson(v.T_m_b)}});
  }
  nlohmann::json edges = nlohmann::json::array();
  for (const core::Edge& e : h.edges) {
    edges.push_back({{"from", e.from},
                     {"to", e.to},
                     {"kind", core::EdgeKindName(e.kind)},
                     {"t_from_to", PoseToJson(e.T_from_to)}});
  }
  const core::CameraCalibration& c = h.camera;
  return {{"camera",
           {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx},
            {"cy", c.cy}, {"depth_scale", c.depth_scale}, {"stereo_baseline", c.stereo_baseline},
            {"t_base_camera", PoseToJson(c.T_base_camera)}}},
          {"vertices", vertices},
          {"edges", edges}};
}

void PrintSessionTable(const std::vector<core::SessionSummary>& sessions, std::ostream& out) {
  if (sessions.empty()) {
    out << "no sessions stored\n";
    return;
  }
  out << std::left << std::setw(5) << "SEQ" << std::setw(38) << "ID" << std::setw(14) << "STATE"
      << std::setw(9) << "VERTICES" << std::setw(11) << "SIZE" << std::setw(22) << "UPLOADED"
      << "NAME\n";
  for (const core::SessionSummary& s : sessions) {
    out << std::left << std::setw(5) << s.upload_seq << std::setw(38) << s.id << std::setw(14)
        << core::SessionStateName(s.state) << std::setw(9) << s.vertex_count << std::setw(11)
        << HumanBytes(s.blob_bytes) << std::setw(22) << FormatTimeMs(s.uploaded_at_ms) << s.name
        << "\n";
  }
}

void PrintSessionDetails(const core::SessionSummary& s, const core::SessionHeader* header,
                         std::ostream& out) {
  out << "session   " << s.id << "\n"
      << "name      " << s.name << "\n"
      << "device    " << s.device << "\n"
      << "state     " << core::SessionStateName(s.state)
      << (s.reason.empty() ? "" : " (" + s.reason + ")") << "\n"
      << "started   " << FormatTimeMs(s.started_at_ms) << "\n"
      << "uploaded  " << FormatTimeMs(s.uploaded_at_ms) << " (#" << s.upload_seq << ")\n"
      << "graph     " << s.vertex_count << " vertices, " << s.edge_count << " edges, "
      << s.keyframe_count << " keyframes\n"
      << "stored    " << HumanBytes(s.blob_bytes) << " of blobs\n"
      << "digest    " << s.content_digest << "\n";
  if (s.automatic_retries > 0 || s.retry_may_help) {
    out << "retries   " << s.automatic_retries << " automatic, " << s.automatic_retries_left
        << " left\n";
  }
  if (const std::string todo = WhatToDo(s); !todo.empty()) out << "next      " << todo << "\n";
  if (header == nullptr) return;
  std::map<std::string, int> labels;
  for (const core::Vertex& v : header->vertices) ++labels[v.label.empty() ? "(none)" : v.label];
  std::map<std::string, int> kinds;
  for (const core::Edge& e : header->edges) ++kinds[core::EdgeKindName(e.kind)];
  out << "camera    " << header->camera.width << "x" << header->camera.height << ", fx "
      << header->camera.fx << ", fy " << header->camera.fy << "\n";
  out << "labels   ";
  for (const auto& [label, count] : labels) out << " " << label << " x" << count;
  out << "\nedges    ";
  for (const auto& [kind, count] : kinds) out << " " << kind << " x" << count;
  out << "\n";
}

std::vector<core::StampedPose> PosesForTum(const std::vector<TrajectoryPose>& trajectory,
                                           bool* index_as_time) {
  *index_as_time = trajectory.size() > 1;
  for (const TrajectoryPose& p : trajectory) {
    if (p.timestamp != trajectory.front().timestamp) *index_as_time = false;
  }
  std::vector<core::StampedPose> poses;
  for (const TrajectoryPose& p : trajectory) {
    const double t = *index_as_time ? static_cast<double>(poses.size()) : p.timestamp;
    poses.push_back({t, p.T_map_base});
  }
  return poses;
}

}  // namespace exomap::client
