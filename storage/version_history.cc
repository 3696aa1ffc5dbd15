#include "storage/version_history.h"

#include <vector>

namespace exomap::storage {
namespace {

using core::Status;
using core::StatusOr;

StatusOr<std::vector<int64_t>> ReadAllVersions(Db* db) {
  StatusOr<Stmt> stmt = db->Prepare("SELECT version FROM map_versions ORDER BY version");
  if (!stmt.ok()) return stmt.status();
  std::vector<int64_t> versions;
  Status read = stmt->ForEachRow([&](const Stmt& r) {
    versions.push_back(r.Int(0));
    return Status::Ok();
  });
  if (!read.ok()) return read;
  return versions;
}

StatusOr<bool> VersionExists(Db* db, int64_t version) {
  StatusOr<Stmt> stmt = db->Prepare("SELECT 1 FROM map_versions WHERE version = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, version);
  return stmt->Step();
}

// (session id, disconnected) of one version in merge order; empty for version 0.
StatusOr<std::vector<std::pair<std::string, bool>>> ReadSessionsOf(Db* db, int64_t version) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT session_id, disconnected FROM version_sessions WHERE version = ? ORDER BY position");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, version);
  std::vector<std::pair<std::string, bool>> sessions;
  Status read = stmt->ForEachRow([&](const Stmt& r) {
    sessions.emplace_back(r.Text(0), r.Int(1) != 0);
    return Status::Ok();
  });
  if (!read.ok()) return read;
  return sessions;
}

Status SetState(Db* db, const std::string& id, core::SessionState state, const std::string& reason,
                const char* only_when_state = nullptr) {
  std::string sql = "UPDATE sessions SET state = ?, reason = ? WHERE id = ?";
  if (only_when_state) sql += " AND state = ?";
  StatusOr<Stmt> stmt = db->Prepare(sql);
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, std::string_view(core::SessionStateName(state))).Bind(2, reason).Bind(3, id);
  if (only_when_state) stmt->Bind(4, std::string_view(only_when_state));
  return stmt->Run();
}

Status SetHead(Db* db, int64_t version) {
  StatusOr<Stmt> head = db->Prepare("UPDATE map_head SET version = ? WHERE id = 1");
  if (!head.ok()) return head.status();
  head->Bind(1, version);
  EXOMAP_RETURN_IF_ERROR(head->Run());
  if (db->Changes() != 1) return core::DataLoss("the map_head row is missing");
  return Status::Ok();
}

// Sessions kept by the rollback get the state `to_version` recorded for them: a session that
// a later merge linked to the map is disconnected again when `to_version` had it so.
Status RestoreKeptStates(Db* db, int64_t to_version,
                         const std::vector<std::pair<std::string, bool>>& kept) {
  const std::string why = "not linked to the map frame at map version " + std::to_string(to_version);
  for (const auto& [id, disconnected] : kept) {
    if (disconnected) {
      EXOMAP_RETURN_IF_ERROR(SetState(db, id, core::SessionState::kDisconnected, why, "merged"));
    } else {
      EXOMAP_RETURN_IF_ERROR(SetState(db, id, core::SessionState::kMerged, "", "disconnected"));
    }
  }
  return Status::Ok();
}

StatusOr<int64_t> ReadParent(Db* db, int64_t version) {
  StatusOr<Stmt> stmt = db->Prepare("SELECT parent FROM map_versions WHERE version = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, version);
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) return core::NotFound("no map version " + std::to_string(version));
  return stmt->Int(0);
}

}  // namespace

StatusOr<int64_t> ReadLastVersionNumber(Db* db) {
  StatusOr<int64_t> last = db->QueryInt("SELECT last_version FROM version_counter WHERE id = 1");
  if (last.status().code() == core::StatusCode::kNotFound) {
    return core::DataLoss("the version_counter row is missing");
  }
  return last;
}

Status RecordVersionNumber(Db* db, int64_t version) {
  StatusOr<Stmt> stmt = db->Prepare(
      "UPDATE version_counter SET last_version = max(last_version, ?) WHERE id = 1");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, version);
  EXOMAP_RETURN_IF_ERROR(stmt->Run());
  if (db->Changes() != 1) return core::DataLoss("the version_counter row is missing");
  return Status::Ok();
}

StatusOr<std::set<int64_t>> ReadHeadLine(Db* db) {
  StatusOr<Stmt> stmt = db->Prepare(
      "WITH RECURSIVE line(v) AS (SELECT version FROM map_head WHERE id = 1 AND version > 0 "
      "UNION SELECT parent FROM map_versions, line WHERE version = v AND parent > 0) "
      "SELECT v FROM line");
  if (!stmt.ok()) return stmt.status();
  std::set<int64_t> line;
  Status read = stmt->ForEachRow([&](const Stmt& r) {
    line.insert(r.Int(0));
    return Status::Ok();
  });
  if (!read.ok()) return read;
  return line;
}

StatusOr<std::string> DescribeStoredVersions(Db* db) {
  StatusOr<std::vector<int64_t>> versions = ReadAllVersions(db);
  if (!versions.ok()) return versions.status();
  if (versions->empty()) return std::string("no version exists yet (nothing merged)");
  const int64_t first = versions->front(), last = versions->back();
  if (last - first + 1 == static_cast<int64_t>(versions->size())) {
    if (first == last) return "only version " + std::to_string(first) + " exists";
    return "versions " + std::to_string(first) + "\u2013" + std::to_string(last) + " exist";
  }
  std::string list;
  for (int64_t v : *versions) list += (list.empty() ? "" : ", ") + std::to_string(v);
  return "versions " + list + " exist";
}

StatusOr<core::RollbackResult> RollbackRows(Db* db, int64_t to_version) {
  if (to_version < 0) {
    return core::InvalidArgument("cannot roll back to version " + std::to_string(to_version) +
                                 ": versions start at 1 (0 is the empty map)");
  }
  StatusOr<int64_t> head = db->QueryInt("SELECT version FROM map_head WHERE id = 1");
  if (!head.ok()) return head.status();
  core::RollbackResult result{*head, to_version, {}};
  if (to_version == *head) return result;
  if (to_version > 0) {
    StatusOr<bool> exists = VersionExists(db, to_version);
    if (!exists.ok()) return exists.status();
    if (!*exists) {
      StatusOr<std::string> stored = DescribeStoredVersions(db);
      if (!stored.ok()) return stored.status();
      return core::NotFound("no map version " + std::to_string(to_version) + "; " + *stored);
    }
    StatusOr<std::set<int64_t>> line = ReadHeadLine(db);
    if (!line.ok()) return line.status();
    if (!line->count(to_version)) {
      return core::FailedPrecondition(
          "map version " + std::to_string(to_version) + " is not on the head's line (head is " +
          std::to_string(*head) + "): an earlier rollback abandoned it; remerge its sessions "
          "(RemergeSession) instead");
    }
  }
  auto dropped = ReadSessionsOf(db, *head);
  if (!dropped.ok()) return dropped.status();
  auto kept = ReadSessionsOf(db, to_version);
  if (!kept.ok()) return kept.status();
  std::set<std::string> kept_ids;
  for (const auto& s : *kept) kept_ids.insert(s.first);
  const std::string reason = "rolled back to version " + std::to_string(to_version);
  for (const auto& [id, disconnected] : *dropped) {
    if (kept_ids.count(id)) continue;
    EXOMAP_RETURN_IF_ERROR(SetState(db, id, core::SessionState::kRolledBack, reason));
    result.rolled_back_sessions.push_back(id);
  }
  EXOMAP_RETURN_IF_ERROR(RestoreKeptStates(db, to_version, *kept));
  EXOMAP_RETURN_IF_ERROR(SetHead(db, to_version));
  return result;
}

Status CheckSessionNotOnHeadLine(Db* db, const std::string& id) {
  StatusOr<std::set<int64_t>> line = ReadHeadLine(db);
  if (!line.ok()) return line.status();
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT version FROM version_sessions WHERE session_id = ?1 "
      "UNION SELECT version FROM map_versions WHERE merged_session = ?1 ORDER BY 1");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  std::vector<int64_t> holding;
  EXOMAP_RETURN_IF_ERROR(stmt->ForEachRow([&](const Stmt& r) {
    if (line->count(r.Int(0))) holding.push_back(r.Int(0));
    return Status::Ok();
  }));
  if (holding.empty()) return Status::Ok();
  const int64_t first = holding.front(), last = holding.back();
  StatusOr<int64_t> before = ReadParent(db, first);
  if (!before.ok()) return before.status();
  const std::string versions = first == last ? "version " + std::to_string(first)
                                             : "versions " + std::to_string(first) + ".." +
                                                   std::to_string(last);
  return core::FailedPrecondition("session " + id + " is part of map " + versions +
                                  "; roll back to version " + std::to_string(*before) +
                                  " first, then delete it");
}

StatusOr<int64_t> DeleteVersionsHolding(Db* db, const std::string& id) {
  StatusOr<Stmt> stmt = db->Prepare(
      "DELETE FROM map_versions WHERE version IN (SELECT version FROM version_sessions "
      "WHERE session_id = ?1) OR merged_session = ?1");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  EXOMAP_RETURN_IF_ERROR(stmt->Run());
  return db->Changes();
}

}  // namespace exomap::storage
