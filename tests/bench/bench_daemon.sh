# bench_daemon.sh: the exomapd that tests/bench's sweep scripts run, sourced by them.
# Needs BIN (the folder of exomapd). Defines:
#   start_daemon RUN_DIR  starts exomapd on a fresh store RUN_DIR/exomap.db, 127.0.0.1 on a
#                         port it picks, log in RUN_DIR/exomapd.log; sets DAEMON_PID and
#                         DAEMON_ADDRESS, or exits 1 when it does not start within 20 s;
#   stop_daemon           stops it with SIGTERM and waits (nothing when none runs); the
#                         sourcing script's EXIT trap calls it.

DAEMON_PID=""
DAEMON_ADDRESS=""

stop_daemon() {
  if [ -n "$DAEMON_PID" ] && kill -0 "$DAEMON_PID" 2>/dev/null; then
    kill -TERM "$DAEMON_PID"; wait "$DAEMON_PID" 2>/dev/null || true
  fi
  DAEMON_PID=""
}
trap stop_daemon EXIT

start_daemon() {
  local run_dir=$1
  "$BIN/exomapd" --store "$run_dir/exomap.db" --listen 127.0.0.1:0 >"$run_dir/exomapd.log" 2>&1 &
  DAEMON_PID=$!
  for _ in $(seq 100); do
    DAEMON_ADDRESS=$(sed -n 's/^listening on \(127\.0\.0\.1:[0-9]*\)$/\1/p' "$run_dir/exomapd.log")
    [ -n "$DAEMON_ADDRESS" ] && return 0
    sleep 0.2
  done
  echo "$(basename "$0"): exomapd did not start, see $run_dir/exomapd.log" >&2
  exit 1
}
