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
# store nothing. The daemon holds one upload in memory until it is stored. Default 2 GiB.
max_upload_bytes: 2147483648

# Upper bound of the in-memory cache of blobs (images, clouds) read from the store. Default 256 MiB.
blob_cache_bytes: 268435456

# On SIGTERM or SIGINT, in-flight requests get this many seconds to finish; uploads still
# running after it are cancelled and store nothing. Default 10.
shutdown_grace_seconds: 10

# PlanPath stops searching after this many seconds, or at the call's own deadline when that
# comes first. Default 2.
plan_timeout_seconds: 2

# Log level on stderr: trace, debug, info, warn or error. Default info.
log_level: info

# Limits on the content of one upload (refused with INVALID_ARGUMENT or RESOURCE_EXHAUSTED).
upload_limits:
  max_image_width: 4096      # pixels; the calibration and every image must be within it
  max_image_height: 4096
  max_vertices: 100000       # pose-graph vertices per session
  max_cloud_points: 2000000  # points in one keyframe's submap
