# Example configuration of exomapd. Every key is optional: exomapd runs with no config at all.
# Start with: exomapd --config /etc/exomap/exomapd.yaml   (flags --store and --listen override)
# Unknown keys are an error, so a typo never goes unnoticed.

# SQLite store file. Default: $EXOMAP_STORE, else $XDG_DATA_HOME/exomap/exomap.db,
# else ~/.local/share/exomap/exomap.db. Its directory is created if missing.
store: /var/lib/exomap/exomap.db

# Address to serve gRPC on, HOST:PORT. Port 0 picks a free port; exomapd prints the chosen
# one on stdout as "listening on HOST:PORT". Default 127.0.0.1:50051 (loopback only).
listen: 127.0.0.1:50051

# Largest single gRPC message accepted, in bytes (one keyframe: colour + depth + right image
# + cloud). Larger messages fail with RESOURCE_EXHAUSTED. Default 64 MiB.
max_message_bytes: 67108864

# Largest whole session upload, in bytes; larger uploads fail with RESOURCE_EXHAUSTED and
# store nothing. An upload's keyframes wait in a temporary file beside the store (the
# daemon holds one keyframe of each upload in memory) until it is stored. Default 2 GiB.
max_upload_bytes: 2147483648

# Upper bound of the in-memory cache of blobs (images, clouds, features) read from the store.
# A merge reads each place candidate's features and depth once or twice. The cache is
# emptied whenever the merge queue runs empty (it serves merges; an idle daemon does not
# keep it). Default 64 MiB.
blob_cache_bytes: 67108864

# On SIGTERM or SIGINT, in-flight requests get this many seconds to finish; uploads still
# running after it are cancelled and store nothing. Default 10.
shutdown_grace_seconds: 10

# PlanPath stops searching after this many seconds, or at the call's own deadline when that
# comes first. Default 2.
plan_timeout_seconds: 2

# Log level on stderr: trace, debug, info, warn or error. Default info.
log_level: info

# Log format on stderr: text (a line of time, level and message) or json (one object a
# line, {"time", "level", "message"}, for journald forwarders and log collectors). The
# flag --log-format overrides it. Default text.
log_format: text

# Limits on the content of one upload (refused with INVALID_ARGUMENT or RESOURCE_EXHAUSTED).
upload_limits:
  max_image_width: 4096      # pixels; the calibration and every image must be within it
  max_image_height: 4096
  max_vertices: 100000       # pose-graph vertices per session
  max_cloud_points: 2000000  # points in one keyframe's submap
  # What a walk through a building can be; a session beyond them is refused at upload
  # (INVALID_ARGUMENT naming the vertex or edge), before it can size the map after itself.
  max_extent_m: 1000         # the vertices' bounding box, along any axis
  max_path_length_m: 20000   # the whole walk, vertices in time order
  max_speed_mps: 5           # an odometry edge's length over the time between its vertices (+1 m)

# Calls at once, and idle uploads. Each call in flight holds a thread of the daemon (and an
# upload its keyframes), so these bound what clients can make it hold. A call beyond a bound
# is refused at once with RESOURCE_EXHAUSTED naming the key; retry when one has finished.
calls:
  max_uploads: 8     # UploadSession calls at once. Default 8.
  max_streams: 64    # long-lived streams at once: WatchMap, WatchSession, TrackSession,
                     # ExportMap and UploadSession (an upload takes one of each). Default 64.
  # An upload whose client sends nothing for this many seconds (between two messages; a
  # whole keyframe must arrive within it) is ended with DEADLINE_EXCEEDED and stores
  # nothing. Default 30.
  upload_idle_timeout_seconds: 30
  # A TrackSession whose controller sends no keyframe for this many seconds is ended with
  # DEADLINE_EXCEEDED (its thread and slot freed); the controller opens a new one. Default
  # 120.
  track_idle_timeout_seconds: 120

# How many of the newest merged sessions a merge may still move (pose-graph optimisation).
# Older sessions are settled: held where they are, and their part of the lifelong map is
# folded once and kept, so a merge costs the same on walk 500 as on walk 5. Larger values
# let later walks correct more of the past at a cost that grows with this number;
# 0 keeps every session active (the cost then grows with the number of walks). Default 3.
active_sessions: 3

# A session the merge's own checks refused (an implausible move of earlier sessions, a
# failed optimisation) is merged again by itself after a later walk of the same places
# merges, at most this many times (docs/operations.md); 0: never. `exomap sessions show`
# prints the retries left. Default 3.
automatic_retries: 3

# How far one merge may move a session already in the map: its largest vertex move may be
# max_translation_m plus translation_per_metre of the session's walked path (and likewise
# for rotation). A merge that bends an earlier walk further is refused as implausible (wrong
# edges), and retried by itself later. A disconnected part joining the map may move rigidly
# by any amount; only what remains after the best rigid fit counts.
merge_limits:
  max_translation_m: 0.5
  max_rotation_rad: 0.1
  translation_per_metre: 0.02
  rotation_rad_per_metre: 0.005

# CPU priority of background work: merges, rollbacks and remerges, and the feature extraction
# of uploads run this much nicer (Linux nice, 0-19) than the calls a controller waits for
# (Localize, TrackSession, PlanPath), so that on a small machine a merge takes the cores only
# when no query needs them. The price: under sustained query load merges take longer.
# 0 runs them at the daemon's own priority. Default 10.
background_nice: 10

# Upper bound of the session octrees kept between merges (volumetric maps at their poses of
# the head version), least recently used evicted first; a miss reads the session's stored
# submap. A merge itself holds the octrees it folds (active_sessions + 2 sessions, some
# 40 MB each in a building of a few rooms) while it runs, whatever this bound. Besides this
# cache and blob_cache_bytes, the daemon holds the head version's layers (lifelong octree,
# elevation map, roadmap; the settled octree only during a merge), whose size follows the
# building, not the number of walks. Default 64 MiB.
map_cache_bytes: 67108864

# How a session that a merge moved (one of the newest active_sessions) gets its volumetric
# map at its new poses. cast: its rays are cast again, on every core; the lifelong map and
# every change report are exactly those of replaying all walks from nothing. resample: its
# stored submap is re-placed by a rigid correction per few keyframes (cast again where that
# bends it more than a voxel): about 4x cheaper per moved session, but surfaces may land
# half a voxel off and some of those shifts are reported as changes. Default cast.
moved_session_maps: cast

# Keyframes whose features are extracted, or whose place candidates are registered, at
# once during a merge. 0 uses every core. The merge's result does not depend on it.
workers: 0

# TLS with gRPC's own credentials, PEM files (docs/operations.md, "Security", shows how to
# make them). cert and key go together; without them exomapd serves plaintext. Any listen
# address other than loopback (127.0.0.0/8, ::1, localhost) is refused unless both tls and
# auth.tokens_file are set. The paths are read at start; the files behind them are read
# again every reload_seconds (default 60), so a renewed certificate, key or CA serves new
# connections without a restart (replace the files, key first, e.g. with mv).
# tls:
#   cert: /etc/exomap/server.pem    # server certificate chain (subjectAltName = the address
#                                   # clients connect to)
#   key: /etc/exomap/server.key     # its private key
#   client_ca: /etc/exomap/ca.pem   # optional: clients must present a certificate signed by
#                                   # this CA (else the handshake fails)
#   reload_seconds: 60              # how often the three files are read again

# Roles. tokens_file holds one "ROLE NAME SHA256HEX" line per token (ROLE controller,
# uploader or admin; NAME for the audit log; the token's SHA-256, not the token), or
# "ROLE NAME cn:COMMONNAME" for a verified client certificate; '#' comments. A bad line stops
# the start naming the line. Re-read on SIGHUP (systemctl reload exomapd); a bad file then
# keeps the previous tokens. Without tokens_file every caller may call everything.
# audit_log: one line per DeleteSession, Rollback, RemergeSession and RetrainVocabulary
# (who, peer, what, when, result). Default: beside the store, <store dir>/<name>.audit.log.
# It is rotated past audit_log_max_bytes (default 16 MiB; 0: never, for an outside
# logrotate, which then sends SIGHUP to reopen it) into PATH.1 ... PATH.<audit_log_keep>
# (default 5).
# auth:
#   tokens_file: /etc/exomap/tokens
#   audit_log: /var/lib/exomap/exomap.audit.log
#   audit_log_max_bytes: 16777216
#   audit_log_keep: 5
