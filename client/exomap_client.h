#pragma once
// The C++ client library of exomapd: what the `exomap` CLI and an exoskeleton controller
// link to. Every call returns a core::Status carrying the server's code and message.

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "api/events.h"
#include "client/connection.h"
#include "core/common/status.h"
#include "core/session/session.h"
#include "core/store/map_store.h"
#include "core/store/session_store.h"

namespace exomap::client {

// The generated stubs, defined in client/stubs.h (not part of the public headers).
struct SessionStub;
struct AdminStub;
struct MapStub;

struct ClientOptions {
  std::chrono::seconds call_timeout{30};     // unary calls
  std::chrono::seconds upload_timeout{1800};  // one whole upload
  // Rollback, remerge, retraining and exports: they wait for a running merge to end.
  std::chrono::seconds admin_timeout{1800};
  int64_t max_message_bytes = 64ll << 20;
};

// Result of an upload.
struct UploadResult {
  core::SessionSummary session;
  bool already_stored = false;
};

// A stored session and, when asked for, its graph.
struct SessionDetails {
  core::SessionSummary summary;
  std::optional<core::SessionHeader> header;
};

// Where a session's merge stands (exomap.v1.MergeProgress).
using api::MergeProgress;

// One optimised pose of a trajectory in the map frame.
struct TrajectoryPose {
  int64_t vertex_id = 0;
  double timestamp = 0;
  core::Pose T_map_base;
};

// A session's optimised trajectory at a map version.
struct Trajectory {
  int64_t map_version = 0;
  bool disconnected = false;
  std::vector<TrajectoryPose> poses;
  // The edges merges added with an end in this session (inter-session edges both ways,
  // merge-found loops within it); `inliers` is not sent and stays 0.
  std::vector<core::InterSessionEdge> map_edges;
};

// One map version as ListVersions reports it.
struct MapVersion {
  core::MapVersionInfo info;  // blob_names stays empty; has_octree says what matters
  bool has_octree = false;
};

// What RetrainVocabulary did.
struct VocabularyRetraining {
  int64_t words = 0;
  int64_t training_sessions = 0;
  int64_t keyframes_reindexed = 0;
  int64_t keyframes_indexed = 0;
  double seconds = 0;
};

// The voxels one merge removed from and added to the map (their centres, map frame).
struct MapChanges {
  int64_t version = 0;
  double resolution = 0;
  std::vector<Eigen::Vector3f> removed;
  std::vector<Eigen::Vector3f> added;
};

// The file formats ExportMap writes.
enum class MapExportFormat { kOctomapBt, kCloudPly };

// What ExportMap wrote.
struct ExportedMap {
  int64_t version = 0;
  int64_t bytes = 0;
};

// Called after each keyframe is sent: (keyframes sent, keyframes in total).
using UploadProgress = std::function<void(int, int)>;

class ExomapClient {
 public:
  // Creates a client for "host:port" (plaintext, no token). Connecting is lazy: the first
  // call reports failures.
  explicit ExomapClient(const std::string& address, const ClientOptions& options = {});
  // Creates a client for a connection (TLS and token as it says); lazy as above.
  explicit ExomapClient(const Connection& connection, const ClientOptions& options = {});
  ~ExomapClient();

  // Reads the bundle in `dir` and uploads it, one keyframe in memory at a time, refusing
  // exactly the bundles ReadBundle (`exomap bundle validate`) refuses: the bundle is opened
  // with OpenBundle before anything is sent, and each keyframe's files are validated as they
  // are read; on a bad one the upload is cancelled (the server stores nothing). The error
  // is the local one, naming the file.
  core::StatusOr<UploadResult> UploadBundle(const std::filesystem::path& dir,
                                            const UploadProgress& progress = {});

  // Uploads a session held in memory.
  core::StatusOr<UploadResult> UploadSession(const core::Session& session);

  // Returns one session's summary, and its vertices and edges when include_graph is set.
  core::StatusOr<SessionDetails> GetSession(const std::string& id, bool include_graph = false);

  // Returns every stored session in upload order (following all pages).
  core::StatusOr<std::vector<core::SessionSummary>> ListSessions();

  // Deletes a session; returns its summary as it was.
  core::StatusOr<core::SessionSummary> DeleteSession(const std::string& id);

  // Follows a session's merge, calling `on_progress` for every update, until it has ended;
  // returns the last update (done, with the final state and reason).
  core::StatusOr<MergeProgress> WatchSession(const std::string& id,
                                             const std::function<void(const MergeProgress&)>& on_progress = {},
                                             std::chrono::seconds timeout = std::chrono::seconds(3600));

  // Returns a merged session's optimised trajectory in the map frame and the merge-made
  // edges that touch it. INVALID_ARGUMENT when an edge's information is not 36 values.
  core::StatusOr<Trajectory> GetTrajectory(const std::string& session_id);

  // Returns every map version, oldest first, and the head (0 when the map is empty).
  core::StatusOr<std::vector<MapVersion>> ListVersions(int64_t* head = nullptr);

  // Makes `to_version` head; the later sessions become rolled_back.
  core::StatusOr<core::RollbackResult> Rollback(int64_t to_version);

  // Queues a rolled-back or rejected session to be merged again; returns it as queued.
  core::StatusOr<core::SessionSummary> RemergeSession(const std::string& id);

  // Retrains the vocabulary and re-indexes every keyframe.
  core::StatusOr<VocabularyRetraining> RetrainVocabulary();

  // Returns the removed and added voxels of a version (0 = head).
  core::StatusOr<MapChanges> GetChanges(int64_t version = 0);

  // Streams a version's (0 = head) lifelong map into `file` (written whole or not at all:
  // a temporary file is renamed when the stream ended well).
  core::StatusOr<ExportedMap> ExportMap(MapExportFormat format, const std::filesystem::path& file,
                                        int64_t version = 0);

  // Asks the standard grpc.health.v1 service; true when SERVING.
  core::StatusOr<bool> IsServing();

  // The underlying channel, for callers that need their own stubs.
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }

 private:
  std::unique_ptr<grpc::ClientContext> MakeContext(std::chrono::seconds timeout) const;

  ClientOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<SessionStub> sessions_;
  std::unique_ptr<AdminStub> admin_;
  std::unique_ptr<MapStub> maps_;
};

}  // namespace exomap::client
