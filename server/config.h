#pragma once
// exomapd's configuration: defaults, then a YAML file, then command-line flags.
// deploy/exomapd.yaml documents every key.

#include <cstdint>
#include <string>

#include "core/common/status.h"
#include "core/pose_graph/multi_session.h"
#include "core/session/session_validation.h"

namespace exomap::server {

// TLS with gRPC's own credentials (PEM files). Without cert and key exomapd serves plaintext.
struct TlsConfig {
  std::string cert;       // server certificate chain
  std::string key;        // its private key
  std::string client_ca;  // when set, clients must present a certificate signed by it
  // The three files are read again this often; a changed certificate or CA serves new
  // connections from then on (renewal without restart).
  int reload_seconds = 60;
  bool enabled() const { return !cert.empty() || !key.empty(); }
};

// Roles by bearer token or client certificate (docs/operations.md, "Security").
struct AuthConfig {
  std::string tokens_file;  // ROLE NAME SHA256HEX lines; empty: every caller may do everything
  std::string audit_log;    // admin actions; empty: beside the store (DefaultAuditLogPath)
  int64_t audit_log_max_bytes = 16ll << 20;  // rotated past this; 0: never (outside logrotate)
  int audit_log_keep = 5;                    // rotated files kept (PATH.1 ... PATH.keep)
};

// Calls in flight at once, and how long an upload may wait for its client (calls: in the
// YAML). A call beyond a bound is refused with RESOURCE_EXHAUSTED naming the key.
struct CallsConfig {
  int max_uploads = 8;                       // UploadSession calls at once
  int max_streams = 64;                      // WatchMap, WatchSession, TrackSession, UploadSession
  double upload_idle_timeout_seconds = 30;   // an upload receiving nothing this long is cancelled
  double track_idle_timeout_seconds = 120;   // a TrackSession receiving nothing this long ends
};

struct ServerConfig {
  std::string store_path;                      // SQLite file; DefaultStorePath() when empty
  std::string listen = "127.0.0.1:50051";      // host:port; port 0 picks a free one
  int64_t max_message_bytes = 64ll << 20;      // one gRPC message (one keyframe)
  int64_t max_upload_bytes = 2048ll << 20;     // one whole session upload
  int64_t blob_cache_bytes = 64ll << 20;       // lazy blob cache bound
  int shutdown_grace_seconds = 10;             // in-flight RPCs get this long on SIGTERM
  double plan_timeout_seconds = 2.0;           // PlanPath stops by then (or the call's deadline)
  std::string log_level = "info";              // trace, debug, info, warn, error
  std::string log_format = "text";             // text, or json: one JSON object a line
  core::UploadLimits upload_limits;            // per-upload content limits
  int active_sessions = 3;                     // newest map-frame sessions a merge may move
  // Times a session refused by the merge's own checks is merged again by itself, each after
  // a later walk of the same places merged (core/pipeline/merge_retries.h); 0: never.
  int automatic_retries = 3;
  // How far one merge may move sessions already in the map (key merge_limits); a merge that
  // moves one further is refused, and retried later (automatic_retries).
  core::DisplacementLimits merge_limits;
  // Nice value added to merges, administrative tasks and feature extraction of uploads, so
  // that Localize, TrackSession and PlanPath get the cores first (0: same priority).
  int background_nice = 10;
  int64_t map_cache_bytes = 64ll << 20;        // session octrees kept in memory
  // How a session a merge moved gets its octree: "cast" (its rays again, exact) or
  // "resample" (its stored submap re-placed, cheaper, may report surface shifts as changes).
  std::string moved_session_maps = "cast";
  bool benchmark_full_replay = false;          // benchmark baseline: re-fold everything
  int workers = 0;                             // keyframes processed at once; 0: every core
  CallsConfig calls;
  TlsConfig tls;
  AuthConfig auth;
};

// $EXOMAP_STORE if set, else $XDG_DATA_HOME/exomap/exomap.db, else
// $HOME/.local/share/exomap/exomap.db, else ./exomap.db.
std::string DefaultStorePath();

// Reads keys from a YAML file into `config`; unknown keys and bad values are errors naming
// the key, so a typo never goes unnoticed.
core::Status LoadConfigFile(const std::string& path, ServerConfig* config);

// True for a listen host that only this machine can reach: 127.0.0.0/8, ::1, localhost.
bool IsLoopbackHost(const std::string& host);

// Ok for HOST:PORT with a port 0..65535 (0: the kernel picks a free one); otherwise an error
// "<what> must be HOST:PORT with a port 1-65535 ...", so `what` names the flag or key.
core::Status CheckListenAddress(const std::string& what, const std::string& listen);

// Checks that values are usable (positive limits, host:port form, known log level, TLS
// cert and key together) and that a listen address other machines can reach has both TLS
// and a tokens file.
core::Status ValidateConfig(const ServerConfig& config);

}  // namespace exomap::server
