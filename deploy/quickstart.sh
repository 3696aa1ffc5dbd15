#!/usr/bin/env bash
# Installs what is missing, builds, starts exomapd with its embedded SQLite store, and runs
# the main job end to end: the paper's Section IV-D experiment on simulated walks with
# ground truth (a meeting room, a corridor and an office; three sessions):
#   each session is uploaded and merged into the lifelong map, its optimised poses are
#   compared with the ground truth, what changed is counted, and the path from the same
#   start in the corridor to the same goal in the office is planned and drawn. Expected,
#   as in the paper's Fig. 5: direct through the corridor; rerouted through the meeting
#   room (an obstacle blocks the corridor); direct again (the obstacle is gone).
#   A restart then shows the map is kept.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
echo "== building exomapd, exomap and exomap-sim (first time: several minutes)"
# Only the three tools this script runs, not the test suite (deploy/test.sh builds that).
./deploy/build.sh exomapd exomap exomap-sim >/dev/null
BIN=${EXOMAP_BUILD_DIR:-build}/bin

WORK=${EXOMAP_QUICKSTART_DIR:-out/quickstart}
rm -rf "$WORK" && mkdir -p "$WORK"
STORE="$WORK/exomap.db"
DAEMON_PID=""
stop_daemon() {
  if [ -n "$DAEMON_PID" ] && kill -0 "$DAEMON_PID" 2>/dev/null; then
    kill -TERM "$DAEMON_PID" && wait "$DAEMON_PID" || true
  fi
  DAEMON_PID=""
}
trap stop_daemon EXIT

start_daemon() {
  : >"$WORK/exomapd.out"
  "$BIN/exomapd" --store "$STORE" --listen 127.0.0.1:0 >"$WORK/exomapd.out" 2>>"$WORK/exomapd.log" &
  DAEMON_PID=$!
  ADDR=""
  for _ in $(seq 100); do
    ADDR=$(sed -n 's/^listening on //p' "$WORK/exomapd.out")
    [ -n "$ADDR" ] && break
    kill -0 "$DAEMON_PID" 2>/dev/null || { cat "$WORK/exomapd.log"; exit 1; }
    sleep 0.1
  done
  [ -n "$ADDR" ] || { echo "exomapd did not start; see $WORK/exomapd.log"; exit 1; }
  echo "exomapd listening on $ADDR (store $STORE)"
}
exomap() { "$BIN/exomap" --server "$ADDR" "$@"; }

echo "== starting exomapd"
start_daemon
exomap health

echo "== simulating the three walks of the planning demo (with ground truth)"
"$BIN/exomap-sim" scenario planning-demo --out "$WORK/demo" --seed 1 >/dev/null
SESSIONS=$(sed -n 's/.*"dir": *"\([^"]*\)".*/\1/p' "$WORK/demo/scenario.json")
# The query, in the first session's map frame: "start": [x, y, yaw], "goal": [x, y, yaw].
QUERY=$(tr -d ' \n' <"$WORK/demo/scenario.json")
START=$(echo "$QUERY" | sed -n 's/.*"start":\[\([^],]*\),\([^],]*\),.*/\1 \2/p' |
  awk '{printf "%.2f,%.2f", $1, $2}')
GOAL=$(echo "$QUERY" | sed -n 's/.*"goal":\[\([^],]*\),\([^],]*\),.*/\1 \2/p' |
  awk '{printf "%.2f,%.2f", $1, $2}')

EVAL_ARGS=()
for dir in $SESSIONS; do
  bundle="$WORK/demo/$dir"
  echo "== uploading $dir and merging it into the map"
  exomap upload "$bundle" --wait
  id=$(sed -n 's/^id: *//p' "$bundle/session.yaml" | tr -d '"')
  exomap export poses --session "$id" "$WORK/$dir.poses.txt" >/dev/null
  EVAL_ARGS+=(--est "$WORK/$dir.poses.txt" --gt "$bundle/ground_truth/poses.txt")
  echo "   trajectory error of the sessions merged so far, against ground truth:"
  "$BIN/exomap" eval trajectory "${EVAL_ARGS[@]}" | sed 's/^/   /'
  exomap changes 0 --out "$WORK/$dir.changes" | sed 's/^/   /'
  echo "   path from the corridor ($START) to the office ($GOAL):"
  # A plan that finds no path says why and exits 1; the demo goes on to the next walk.
  { exomap plan --from "$START" --to "$GOAL" --png "$WORK/$dir.path.png" || true; } |
    sed -e '/^  x /d' -e 's/^/   /'
  echo "   map and path drawn in $WORK/$dir.path.png"
done

echo "== restarting exomapd: sessions and map must still be there"
stop_daemon
start_daemon
exomap sessions list
exomap versions list
exomap export octomap "$WORK/lifelong.bt" >/dev/null
exomap export elevation "$WORK/elevation" >/dev/null
echo
echo "Done. The store is $STORE; the daemon log is $WORK/exomapd.log."
echo "The lifelong octree is $WORK/lifelong.bt (octovis); the Nav2 map and terrain picture are in $WORK/elevation/."
echo "Run the daemon yourself with: $BIN/exomapd --store $STORE"
