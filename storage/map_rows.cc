#include "storage/map_rows.h"

#include <cmath>
#include <map>
#include <set>

#include "storage/row_codec.h"
#include "storage/version_blob_rows.h"
#include "storage/version_history.h"

namespace exomap::storage {
namespace {

using core::MapState;
using core::Status;
using core::StatusOr;

std::string VertexName(const std::string& session, int64_t vertex) {
  return "vertex " + std::to_string(vertex) + " of session " + session;
}

bool IsFinite(const core::Pose& pose) {
  return pose.translation.allFinite() && pose.rotation.coeffs().allFinite();
}

Status WithContext(const Status& status, const std::string& context) {
  return Status(status.code(), context + ": " + status.message());
}

Status ValidateEdges(const MapState& state, const std::set<std::string>& sessions) {
  for (size_t i = 0; i < state.inter_session_edges.size(); ++i) {
    const core::InterSessionEdge& e = state.inter_session_edges[i];
    const std::string name = "inter-session edge " + std::to_string(i) + " (" +
                             VertexName(e.from_session, e.from_vertex) + " -> " +
                             VertexName(e.to_session, e.to_vertex) + ")";
    if (!sessions.count(e.from_session) || !sessions.count(e.to_session)) {
      return core::InvalidArgument(name + " names a session that is not in the map state");
    }
    if (!IsFinite(e.T_from_to)) return core::InvalidArgument(name + " has a non-finite pose");
  }
  return Status::Ok();
}

Status CheckSessionsStored(Db* db, const MapState& state) {
  StatusOr<Stmt> stmt = db->Prepare("SELECT 1 FROM sessions WHERE id = ?");
  if (!stmt.ok()) return stmt.status();
  for (const std::string& id : state.sessions) {
    stmt->Reset();
    stmt->Bind(1, id);
    StatusOr<bool> row = stmt->Step();
    if (!row.ok()) return row.status();
    if (!*row) {
      return core::NotFound("map version " + std::to_string(state.version) + " names session " +
                            id + ", which is not stored");
    }
  }
  return Status::Ok();
}

// The next version is one more than the last number handed out, which is above the head
// after a rollback (new versions then branch off the head).
Status CheckNextVersion(Db* db, int64_t version) {
  StatusOr<int64_t> head = ReadMapHead(db);
  if (!head.ok()) return head.status();
  StatusOr<int64_t> newest = ReadLastVersionNumber(db);
  if (!newest.ok()) return newest.status();
  if (version != *newest + 1) {
    return core::FailedPrecondition(
        "cannot commit map version " + std::to_string(version) + ": the head is version " +
        std::to_string(*head) + " and the last number used is " + std::to_string(*newest) +
        ", so the next must be " + std::to_string(*newest + 1) + " (did another merge commit "
        "first?)");
  }
  return Status::Ok();
}

// The new version's parent is the head it was merged on.
Status InsertVersionRow(Db* db, const MapState& state, const VersionCommit& commit) {
  StatusOr<int64_t> head = ReadMapHead(db);
  if (!head.ok()) return head.status();
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO map_versions (version, merged_session, created_at_ms, session_count, "
      "vertex_count, parent) VALUES (?, ?, ?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, state.version).Bind(2, commit.merged_session).Bind(3, commit.created_at_ms);
  stmt->Bind(4, static_cast<int64_t>(state.sessions.size()));
  stmt->Bind(5, static_cast<int64_t>(state.poses.size())).Bind(6, *head);
  return stmt->Run();
}

Status InsertVersionSessions(Db* db, const MapState& state) {
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO version_sessions (version, position, session_id, disconnected) "
      "VALUES (?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  for (size_t i = 0; i < state.sessions.size(); ++i) {
    const std::string& id = state.sessions[i];
    stmt->Reset();
    stmt->Bind(1, state.version).Bind(2, static_cast<int64_t>(i)).Bind(3, id);
    stmt->Bind(4, int64_t{state.disconnected.count(id) ? 1 : 0});
    EXOMAP_RETURN_IF_ERROR(stmt->Run());
  }
  return Status::Ok();
}

Status InsertPoses(Db* db, const MapState& state) {
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO vertex_poses (version, session_id, vertex_id, tx, ty, tz, qx, qy, qz, qw) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  for (const auto& [key, pose] : state.poses) {
    stmt->Reset();
    stmt->Bind(1, state.version).Bind(2, key.first).Bind(3, key.second);
    BindPose(&*stmt, 4, pose);
    Status status = stmt->Run();
    if (!status.ok())
      return WithContext(status, "storing the pose of " + VertexName(key.first, key.second));
  }
  return Status::Ok();
}

Status InsertEdges(Db* db, const MapState& state) {
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO inter_session_edges (version, ordinal, from_session, from_vertex, "
      "to_session, to_vertex, tx, ty, tz, qx, qy, qz, qw, information, inliers) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  for (size_t i = 0; i < state.inter_session_edges.size(); ++i) {
    const core::InterSessionEdge& e = state.inter_session_edges[i];
    stmt->Reset();
    stmt->Bind(1, state.version).Bind(2, static_cast<int64_t>(i));
    stmt->Bind(3, e.from_session).Bind(4, e.from_vertex);
    stmt->Bind(5, e.to_session).Bind(6, e.to_vertex);
    BindPose(&*stmt, 7, e.T_from_to);
    stmt->BindBlob(14, EncodeInformation(e.information)).Bind(15, int64_t{e.inliers});
    EXOMAP_RETURN_IF_ERROR(stmt->Run());
  }
  return Status::Ok();
}

// kNotFound naming the first pose or edge endpoint of `version` whose vertex is not stored.
Status CheckVerticesStored(Db* db, int64_t version) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT s, v FROM (SELECT session_id AS s, vertex_id AS v FROM vertex_poses "
      "WHERE version = ?1 UNION ALL SELECT from_session, from_vertex FROM inter_session_edges "
      "WHERE version = ?1 UNION ALL SELECT to_session, to_vertex FROM inter_session_edges "
      "WHERE version = ?1) WHERE NOT EXISTS (SELECT 1 FROM vertices "
      "WHERE session_id = s AND vertex_id = v) LIMIT 1");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, version);
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) return Status::Ok();
  return core::NotFound("map version " + std::to_string(version) + " names " +
                        VertexName(stmt->Text(0), stmt->Int(1)) + ", which is not stored");
}

Status UpdateSessionAndHead(Db* db, int64_t version, const VersionCommit& commit) {
  StatusOr<Stmt> state = db->Prepare("UPDATE sessions SET state = ?, reason = ? WHERE id = ?");
  if (!state.ok()) return state.status();
  state->Bind(1, std::string_view(core::SessionStateName(commit.merged_session_state)));
  state->Bind(2, commit.reason).Bind(3, commit.merged_session);
  EXOMAP_RETURN_IF_ERROR(state->Run());
  if (db->Changes() != 1)
    return core::NotFound("no session with id '" + commit.merged_session + "'");
  StatusOr<Stmt> head = db->Prepare("UPDATE map_head SET version = ? WHERE id = 1");
  if (!head.ok()) return head.status();
  head->Bind(1, version);
  EXOMAP_RETURN_IF_ERROR(head->Run());
  if (db->Changes() != 1) return core::DataLoss("the map_head row is missing");
  return Status::Ok();
}

Status ReadVersionSessions(Db* db, MapState* state) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT session_id, disconnected FROM version_sessions WHERE version = ? ORDER BY position");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, state->version);
  return stmt->ForEachRow([&](const Stmt& r) {
    state->sessions.push_back(r.Text(0));
    if (r.Int(1) != 0) state->disconnected.insert(state->sessions.back());
    return Status::Ok();
  });
}

Status ReadPoses(Db* db, MapState* state) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT session_id, vertex_id, tx, ty, tz, qx, qy, qz, qw FROM vertex_poses "
      "WHERE version = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, state->version);
  return stmt->ForEachRow([&](const Stmt& r) {
    state->poses.emplace(core::MapVertexKey(r.Text(0), r.Int(1)), PoseFromRow(r, 2));
    return Status::Ok();
  });
}

Status ReadEdges(Db* db, MapState* state) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT from_session, from_vertex, to_session, to_vertex, tx, ty, tz, qx, qy, qz, qw, "
      "information, inliers FROM inter_session_edges WHERE version = ? ORDER BY ordinal");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, state->version);
  return stmt->ForEachRow([&](const Stmt& r) {
    core::InterSessionEdge e;
    e.from_session = r.Text(0);
    e.from_vertex = r.Int(1);
    e.to_session = r.Text(2);
    e.to_vertex = r.Int(3);
    e.T_from_to = PoseFromRow(r, 4);
    StatusOr<core::Matrix6d> information = DecodeInformation(r.Blob(11));
    if (!information.ok()) return information.status();
    e.information = *information;
    e.inliers = static_cast<int>(r.Int(12));
    state->inter_session_edges.push_back(std::move(e));
    return Status::Ok();
  });
}

}  // namespace

Status ValidateMapState(const MapState& state, const std::string& merged_session) {
  const std::string name = "map version " + std::to_string(state.version);
  if (state.version <= 0) return core::InvalidArgument(name + ": versions start at 1");
  const std::set<std::string> sessions(state.sessions.begin(), state.sessions.end());
  if (sessions.size() != state.sessions.size() || sessions.count("")) {
    return core::InvalidArgument(name + " lists an empty or repeated session id");
  }
  if (!sessions.count(merged_session)) {
    return core::InvalidArgument(name + ": the merged session '" + merged_session +
                                 "' is not among its sessions");
  }
  for (const auto& [key, pose] : state.poses) {
    if (!sessions.count(key.first)) {
      return core::InvalidArgument(name + " has a pose for " + VertexName(key.first, key.second) +
                                   ", a session that is not in the map state");
    }
    if (!IsFinite(pose)) {
      return core::InvalidArgument(name + " has a non-finite pose for " +
                                   VertexName(key.first, key.second));
    }
  }
  for (const std::string& id : state.disconnected) {
    if (!sessions.count(id)) {
      return core::InvalidArgument(name + " marks session " + id +
                                   " disconnected but does not list it");
    }
  }
  return ValidateEdges(state, sessions);
}

Status WriteMapVersion(Db* db, const MapState& state, const VersionCommit& commit) {
  EXOMAP_RETURN_IF_ERROR(CheckNextVersion(db, state.version));
  EXOMAP_RETURN_IF_ERROR(CheckSessionsStored(db, state));
  EXOMAP_RETURN_IF_ERROR(InsertVersionRow(db, state, commit));
  EXOMAP_RETURN_IF_ERROR(RecordVersionNumber(db, state.version));
  EXOMAP_RETURN_IF_ERROR(InsertVersionSessions(db, state));
  EXOMAP_RETURN_IF_ERROR(InsertPoses(db, state));
  EXOMAP_RETURN_IF_ERROR(InsertEdges(db, state));
  EXOMAP_RETURN_IF_ERROR(CheckVerticesStored(db, state.version));
  return UpdateSessionAndHead(db, state.version, commit);
}

StatusOr<int64_t> ReadMapHead(Db* db) {
  StatusOr<int64_t> head = db->QueryInt("SELECT version FROM map_head WHERE id = 1");
  if (head.status().code() == core::StatusCode::kNotFound) {
    return core::DataLoss("the map_head row is missing");
  }
  return head;
}

StatusOr<MapState> ReadMapVersion(Db* db, int64_t version) {
  StatusOr<Stmt> stmt = db->Prepare("SELECT 1 FROM map_versions WHERE version = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, version);
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) return core::NotFound("no map version " + std::to_string(version));
  MapState state;
  state.version = version;
  EXOMAP_RETURN_IF_ERROR(ReadVersionSessions(db, &state));
  EXOMAP_RETURN_IF_ERROR(ReadPoses(db, &state));
  EXOMAP_RETURN_IF_ERROR(ReadEdges(db, &state));
  return state;
}

StatusOr<std::vector<core::MapVersionInfo>> ReadVersionInfos(Db* db) {
  StatusOr<std::set<int64_t>> line = ReadHeadLine(db);
  if (!line.ok()) return line.status();
  StatusOr<std::map<int64_t, std::vector<std::string>>> blobs = ReadVersionBlobNames(db);
  if (!blobs.ok()) return blobs.status();
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT v.version, parent, merged_session, created_at_ms, session_count, vertex_count, "
      "v.version = h.version FROM map_versions v, map_head h WHERE h.id = 1 ORDER BY v.version");
  if (!stmt.ok()) return stmt.status();
  std::vector<core::MapVersionInfo> out;
  Status read = stmt->ForEachRow([&](const Stmt& r) {
    core::MapVersionInfo info;
    info.version = r.Int(0);
    info.parent = r.Int(1);
    info.merged_session = r.Text(2);
    info.created_at_ms = r.Int(3);
    info.session_count = r.Int(4);
    info.vertex_count = r.Int(5);
    info.is_head = r.Int(6) != 0;
    info.active = line->count(info.version) > 0;
    if (auto it = blobs->find(info.version); it != blobs->end()) info.blob_names = it->second;
    out.push_back(std::move(info));
    return Status::Ok();
  });
  if (!read.ok()) return read;
  return out;
}

}  // namespace exomap::storage
