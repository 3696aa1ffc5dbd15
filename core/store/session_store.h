#pragma once
// The store interface core/ declares and storage/ implements (docs/architecture.md,
// "Parts and the dependency rule").
// Heavy data (images, clouds, features) lives in blobs, loaded only when asked for.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"

namespace exomap::core {

// What a blob holds. Images are stored encoded as uploaded; clouds as float32 xyz.
enum class BlobKind { kColor, kDepth, kRight, kCloud, kOrbFeatures, kSiftFeatures, kBowVector };

// Returns "color", "depth", "right", "cloud", "orb", "sift" or "bow".
const char* BlobKindName(BlobKind kind);

// A stored session without its vertices, edges or blobs.
struct SessionSummary {
  std::string id;
  std::string name;
  std::string device;
  int64_t started_at_ms = 0;
  int64_t uploaded_at_ms = 0;
  SessionState state = SessionState::kReceived;
  std::string reason;  // why the session is rejected or disconnected; empty otherwise
  int64_t vertex_count = 0;
  int64_t edge_count = 0;
  int64_t keyframe_count = 0;
  int64_t blob_bytes = 0;      // stored size of all its blobs
  std::string content_digest;  // hex SHA-256 of the uploaded content
  int64_t upload_seq = 0;      // 1, 2, 3... in upload order
  // Rejected because the map could not yet explain the session (RecordRejection): a later
  // walk of the same places may let it merge, and exomapd then retries it by itself.
  bool retry_may_help = false;
  int64_t automatic_retries = 0;  // merges exomapd retried of its own accord (StartAutomaticRetry)
  // Retries the daemon's budget still allows: exomapd fills it in for its clients (the store
  // does not know the budget and leaves it 0).
  int64_t automatic_retries_left = 0;
};

// One page of sessions in upload order.
struct SessionPage {
  std::vector<SessionSummary> sessions;
  std::string next_page_token;  // empty on the last page
};

// Outcome of PutSession.
struct PutSessionResult {
  SessionSummary summary;
  bool already_stored = false;  // the same id with the same content was stored before
};

// Persistent storage of sessions. Implementations are safe to call from several threads.
class SessionStore {
 public:
  virtual ~SessionStore() = default;

  // Stores the whole session in one transaction, or nothing. The same id with the same
  // digest returns the stored summary (already_stored); with another digest, kAlreadyExists.
  virtual StatusOr<PutSessionResult> PutSession(const Session& session,
                                                const std::string& content_digest) = 0;

  // Returns the summary of one session, or kNotFound.
  virtual StatusOr<SessionSummary> GetSessionSummary(const std::string& id) = 0;

  // Returns a session's header (calibration, vertices with labels, edges); reads no blob.
  virtual StatusOr<SessionHeader> GetSessionHeader(const std::string& id) = 0;

  // Returns up to page_size sessions in upload order, starting after page_token.
  virtual StatusOr<SessionPage> ListSessions(int page_size, const std::string& page_token) = 0;

  // Deletes a session with its vertices, edges and blobs; kNotFound when absent; refuses
  // (kFailedPrecondition, nothing deleted) a session a version on head's line holds. A
  // rolled-back session goes with the abandoned versions that hold it (docs/operations.md).
  virtual Status DeleteSession(const std::string& id) = 0;

  // Records a new lifecycle state and its reason (and clears retry_may_help).
  virtual Status SetSessionState(const std::string& id, SessionState state,
                                 const std::string& reason) = 0;

  // Records a refused merge: state rejected, the reason, and whether a later walk of the
  // same places may let the session merge (retry_may_help).
  virtual Status RecordRejection(const std::string& id, const std::string& reason,
                                 bool retry_may_help) = 0;

  // The rejected sessions with retry_may_help set and fewer than `max_automatic_retries`
  // automatic retries, in upload order.
  virtual StatusOr<std::vector<SessionSummary>> ListSessionsToRetry(
      int64_t max_automatic_retries) = 0;

  // Puts a rejected session with retry_may_help back to received with `reason` (why it is
  // tried again) and counts one more automatic retry, in one statement; kFailedPrecondition
  // (nothing changed) when the session is not such a rejected session any more.
  virtual Status StartAutomaticRetry(const std::string& id, const std::string& reason) = 0;

  // Returns one blob's bytes (checksum verified, kDataLoss on mismatch), through a cache
  // bounded in bytes. kNotFound when the keyframe has no such blob.
  virtual StatusOr<std::shared_ptr<const std::string>> GetBlob(const std::string& session_id,
                                                               int64_t vertex_id,
                                                               BlobKind kind) = 0;

  // Stores or replaces a derived blob (features, BoW vector) of a keyframe.
  virtual Status PutBlob(const std::string& session_id, int64_t vertex_id, BlobKind kind,
                         const std::string& bytes) = 0;

  // Stores or replaces a session's volumetric submap (core/pipeline/session_submap.h
  // encodes it). kNotFound when the session is not stored.
  virtual Status PutSubmap(const std::string& session_id, const std::string& bytes) = 0;

  // A session's submap bytes as PutSubmap stored them; kNotFound when it has none,
  // kDataLoss when the stored bytes are damaged.
  virtual StatusOr<std::string> GetSubmap(const std::string& session_id) = 0;
};

}  // namespace exomap::core
