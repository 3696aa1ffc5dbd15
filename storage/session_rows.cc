#include "storage/session_rows.h"

#include "storage/row_codec.h"

namespace exomap::storage {
namespace {

using core::Status;
using core::StatusOr;

constexpr const char* kSummaryColumns =
    "id, name, device, started_at_ms, uploaded_at_ms, state, reason, vertex_count, edge_count, "
    "keyframe_count, blob_bytes, content_digest, upload_seq, automatic_retries, retry_may_help";

// Reads the kSummaryColumns of the current row.
StatusOr<core::SessionSummary> SummaryFromRow(const Stmt& row) {
  core::SessionSummary s;
  s.id = row.Text(0);
  s.name = row.Text(1);
  s.device = row.Text(2);
  s.started_at_ms = row.Int(3);
  s.uploaded_at_ms = row.Int(4);
  const std::string state = row.Text(5);
  if (!core::ParseSessionState(state, &s.state)) {
    return core::DataLoss("session " + s.id + " has an unknown state '" + state + "'");
  }
  s.reason = row.Text(6);
  s.vertex_count = row.Int(7);
  s.edge_count = row.Int(8);
  s.keyframe_count = row.Int(9);
  s.blob_bytes = row.Int(10);
  s.content_digest = row.Text(11);
  s.upload_seq = row.Int(12);
  s.automatic_retries = row.Int(13);
  s.retry_may_help = row.Int(14) != 0;
  return s;
}

StatusOr<int64_t> NextUploadSeq(Db* db) {
  StatusOr<Stmt> stmt = db->Prepare(
      "UPDATE upload_counter SET last_seq = last_seq + 1 WHERE id = 1 "
      "RETURNING last_seq");
  if (!stmt.ok()) return stmt.status();
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) return core::DataLoss("the upload_counter row is missing");
  const int64_t seq = stmt->Int(0);
  EXOMAP_RETURN_IF_ERROR(stmt->Run());
  return seq;
}

Status InsertSessionRow(Db* db, const core::SessionHeader& h, int64_t keyframe_count,
                        const std::string& digest, int64_t seq, int64_t uploaded_at_ms,
                        int64_t blob_bytes) {
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO sessions (id, upload_seq, name, device, started_at_ms, uploaded_at_ms, "
      "state, reason, cam_width, cam_height, cam_fx, cam_fy, cam_cx, cam_cy, cam_depth_scale, "
      "cam_tx, cam_ty, cam_tz, cam_qx, cam_qy, cam_qz, cam_qw, cam_stereo_baseline, "
      "vertex_count, edge_count, keyframe_count, blob_bytes, content_digest) VALUES "
      "(?, ?, ?, ?, ?, ?, 'received', '', ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
      "?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  const core::CameraCalibration& c = h.camera;
  stmt->Bind(1, h.id).Bind(2, seq).Bind(3, h.name).Bind(4, h.device);
  stmt->Bind(5, h.started_at_ms).Bind(6, uploaded_at_ms);
  stmt->Bind(7, int64_t{c.width}).Bind(8, int64_t{c.height});
  stmt->Bind(9, c.fx).Bind(10, c.fy).Bind(11, c.cx).Bind(12, c.cy).Bind(13, c.depth_scale);
  BindPose(&*stmt, 14, c.T_base_camera);
  stmt->Bind(21, c.stereo_baseline);
  stmt->Bind(22, static_cast<int64_t>(h.vertices.size()));
  stmt->Bind(23, static_cast<int64_t>(h.edges.size()));
  stmt->Bind(24, keyframe_count);
  stmt->Bind(25, blob_bytes).Bind(26, digest);
  return stmt->Run();
}

Status InsertVertices(Db* db, const core::SessionHeader& h) {
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO vertices (session_id, vertex_id, ordinal, timestamp, tx, ty, tz, qx, qy, "
      "qz, qw, label) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  for (size_t i = 0; i < h.vertices.size(); ++i) {
    const core::Vertex& v = h.vertices[i];
    stmt->Reset();
    stmt->Bind(1, h.id).Bind(2, v.id).Bind(3, static_cast<int64_t>(i)).Bind(4, v.timestamp);
    BindPose(&*stmt, 5, v.T_m_b);
    stmt->Bind(12, v.label);
    Status status = stmt->Run();
    if (!status.ok()) {
      return Status(status.code(), "storing vertex " + std::to_string(v.id) +
                                       " (are vertex ids unique?): " + status.message());
    }
  }
  return Status::Ok();
}

Status InsertEdges(Db* db, const core::SessionHeader& h) {
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO edges (session_id, ordinal, from_vertex, to_vertex, tx, ty, tz, qx, qy, qz, "
      "qw, information, kind) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  for (size_t i = 0; i < h.edges.size(); ++i) {
    const core::Edge& e = h.edges[i];
    stmt->Reset();
    stmt->Bind(1, h.id).Bind(2, static_cast<int64_t>(i)).Bind(3, e.from).Bind(4, e.to);
    BindPose(&*stmt, 5, e.T_from_to);
    stmt->BindBlob(12, EncodeInformation(e.information));
    stmt->Bind(13, std::string_view(core::EdgeKindName(e.kind)));
    Status status = stmt->Run();
    if (!status.ok()) {
      return Status(status.code(), "storing edge " + std::to_string(e.from) + " -> " +
                                       std::to_string(e.to) +
                                       " (are both vertices in the session?): " + status.message());
    }
  }
  return Status::Ok();
}

bool ParseEdgeKind(const std::string& name, core::EdgeKind* kind) {
  for (core::EdgeKind k :
       {core::EdgeKind::kOdometry, core::EdgeKind::kLoop, core::EdgeKind::kInterSession}) {
    if (name == core::EdgeKindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

Status ReadVertices(Db* db, core::SessionHeader* h) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT vertex_id, timestamp, tx, ty, tz, qx, qy, qz, qw, label FROM vertices "
      "WHERE session_id = ? ORDER BY ordinal");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, h->id);
  return stmt->ForEachRow([&](const Stmt& r) {
    core::Vertex v;
    v.id = r.Int(0);
    v.timestamp = r.Real(1);
    v.T_m_b = PoseFromRow(r, 2);
    v.label = r.Text(9);
    h->vertices.push_back(std::move(v));
    return Status::Ok();
  });
}

Status ReadEdges(Db* db, core::SessionHeader* h) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT from_vertex, to_vertex, tx, ty, tz, qx, qy, qz, qw, information, kind FROM edges "
      "WHERE session_id = ? ORDER BY ordinal");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, h->id);
  return stmt->ForEachRow([&](const Stmt& r) {
    core::Edge e;
    e.from = r.Int(0);
    e.to = r.Int(1);
    e.T_from_to = PoseFromRow(r, 2);
    StatusOr<core::Matrix6d> information = DecodeInformation(r.Blob(9));
    if (!information.ok()) return information.status();
    e.information = *information;
    const std::string kind = r.Text(10);
    if (!ParseEdgeKind(kind, &e.kind)) {
      return core::DataLoss("session " + h->id + " has an edge of unknown kind '" + kind + "'");
    }
    h->edges.push_back(std::move(e));
    return Status::Ok();
  });
}

}  // namespace

Status InsertSessionRows(Db* db, const core::SessionHeader& header, int64_t keyframe_count,
                         const std::string& content_digest, int64_t uploaded_at_ms,
                         int64_t blob_bytes, core::SessionSummary* summary) {
  StatusOr<int64_t> seq = NextUploadSeq(db);
  if (!seq.ok()) return seq.status();
  EXOMAP_RETURN_IF_ERROR(InsertSessionRow(db, header, keyframe_count, content_digest, *seq,
                                          uploaded_at_ms, blob_bytes));
  EXOMAP_RETURN_IF_ERROR(InsertVertices(db, header));
  EXOMAP_RETURN_IF_ERROR(InsertEdges(db, header));
  StatusOr<core::SessionSummary> stored = ReadSummary(db, header.id);
  if (!stored.ok()) return stored.status();
  *summary = std::move(stored).value();
  return Status::Ok();
}

Status AddBlobBytes(Db* db, const std::string& session_id, int64_t delta) {
  StatusOr<Stmt> stmt = db->Prepare("UPDATE sessions SET blob_bytes = blob_bytes + ? WHERE id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, delta).Bind(2, session_id);
  return stmt->Run();
}

StatusOr<core::SessionSummary> ReadSummary(Db* db, const std::string& id) {
  StatusOr<Stmt> stmt =
      db->Prepare(std::string("SELECT ") + kSummaryColumns + " FROM sessions WHERE id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) return core::NotFound("no session with id '" + id + "'");
  return SummaryFromRow(*stmt);
}

StatusOr<core::SessionHeader> ReadHeader(Db* db, const std::string& id) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT name, device, started_at_ms, cam_width, cam_height, cam_fx, cam_fy, cam_cx, "
      "cam_cy, cam_depth_scale, cam_tx, cam_ty, cam_tz, cam_qx, cam_qy, cam_qz, cam_qw, "
      "cam_stereo_baseline FROM sessions WHERE id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) return core::NotFound("no session with id '" + id + "'");
  core::SessionHeader h;
  h.id = id;
  h.name = stmt->Text(0);
  h.device = stmt->Text(1);
  h.started_at_ms = stmt->Int(2);
  core::CameraCalibration& c = h.camera;
  c.width = static_cast<int>(stmt->Int(3));
  c.height = static_cast<int>(stmt->Int(4));
  c.fx = stmt->Real(5);
  c.fy = stmt->Real(6);
  c.cx = stmt->Real(7);
  c.cy = stmt->Real(8);
  c.depth_scale = stmt->Real(9);
  c.T_base_camera = PoseFromRow(*stmt, 10);
  c.stereo_baseline = stmt->Real(17);
  EXOMAP_RETURN_IF_ERROR(ReadVertices(db, &h));
  EXOMAP_RETURN_IF_ERROR(ReadEdges(db, &h));
  return h;
}

namespace {

// Every row of a statement selecting kSummaryColumns, in its order.
StatusOr<std::vector<core::SessionSummary>> CollectSummaries(Stmt* stmt) {
  std::vector<core::SessionSummary> out;
  Status read = stmt->ForEachRow([&](const Stmt& r) {
    StatusOr<core::SessionSummary> s = SummaryFromRow(r);
    if (!s.ok()) return s.status();
    out.push_back(std::move(s).value());
    return Status::Ok();
  });
  if (!read.ok()) return read;
  return out;
}

}  // namespace

StatusOr<std::vector<core::SessionSummary>> ReadSummariesAfter(Db* db, int64_t after_seq,
                                                               int limit) {
  StatusOr<Stmt> stmt = db->Prepare(std::string("SELECT ") + kSummaryColumns +
                                    " FROM sessions WHERE upload_seq > ? ORDER BY upload_seq "
                                    "LIMIT ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, after_seq).Bind(2, int64_t{limit});
  return CollectSummaries(&*stmt);
}

StatusOr<std::vector<core::SessionSummary>> ReadSummariesToRetry(Db* db,
                                                                 int64_t max_automatic_retries) {
  StatusOr<Stmt> stmt = db->Prepare(std::string("SELECT ") + kSummaryColumns +
                                    " FROM sessions WHERE state = 'rejected' AND retry_may_help "
                                    "= 1 AND automatic_retries < ? ORDER BY upload_seq");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, max_automatic_retries);
  return CollectSummaries(&*stmt);
}

StatusOr<bool> VertexExists(Db* db, const std::string& session_id, int64_t vertex_id) {
  StatusOr<Stmt> stmt =
      db->Prepare("SELECT 1 FROM vertices WHERE session_id = ? AND vertex_id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, session_id).Bind(2, vertex_id);
  return stmt->Step();
}

}  // namespace exomap::storage
