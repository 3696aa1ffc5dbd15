#!/usr/bin/env bash
# lifelong_bench.sh: does a lifelong map cost the same on walk 20 as on walk 2?
#
# Uploads at least 20 simulated walks of ONE building (the simulator's `exo` scenario, several
# seeds) one after another through a real exomapd on a loopback port with a fresh SQLite
# store, and prints per walk: the walk's duration, the wall time of `exomap upload --wait`
# (upload -> new head), the merge's outcome, the map-layer time by stage (from the daemon's
# "map layers of version N" log line) and the daemon's resident memory once it is idle.
# `--baseline` repeats the sequence with `benchmark_full_replay: true` (re-fold the whole
# lifelong map after a merge that moved earlier sessions) and compares the two final maps.
# Run with --help for the options; the text for docs/benchmarks.md is lifelong_bench.md.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: tests/bench/lifelong_bench.sh [options]

Uploads simulated walks of one building (exomap-sim scenario exo, several seeds) one after
another through a real exomapd (127.0.0.1, port chosen by the daemon, fresh SQLite store)
and prints per walk: walk duration, upload->head wall time, merge state, map-layer time per
stage, daemon RSS when idle; then a summary. Does not build: run ./deploy/build.sh first.

Options:
  --walks N            walks to upload (default 20); seeds are used in order until N walks
  --seeds "S1 S2 ..."  simulator seeds of the exo scenario (default "21 22 23 24"; 5 walks each)
  --work DIR           cache of simulated walks, runs and CSVs (default /tmp/exomap-lifelong-bench);
                       walks already simulated there are reused (delete DIR/walks to regenerate)
  --baseline           run the sequence twice: default config, then with
                       `benchmark_full_replay: true`; compare the final maps (cloud point
                       counts, map-to-map distance, octree files), planned path lengths and
                       every version's change report (added and removed voxels)
  --bin DIR            folder of exomapd, exomap, exomap-sim (default build/bin of the repo,
                       or $EXOMAP_BUILD_DIR/bin)
  --upload-timeout S   bound on each `exomap upload --wait` (default 900 s)
  --idle S             wait after each merge before reading VmRSS (default 1 s)
  --keep-store         keep the SQLite stores (WORK/run-MODE/exomap.db) after the run
  -h, --help           this text

Output: the tables on stdout, WORK/lifelong_<mode>.csv (mode default or full_replay), and per
run WORK/run-<mode>/{exomapd.log,config.yaml,uploads/}. Exit status: 0 when the default run
uploaded every walk, 1 otherwise, 2 for a usage error.
EOF
}

# ---- arguments (paths resolved against the caller's directory, before the cd) ----
COMMAND_LINE=$(printf '%q ' "$0" "$@")
COMMAND_LINE=${COMMAND_LINE% }
WALKS=20
SEEDS="21 22 23 24"
WORK=/tmp/exomap-lifelong-bench
BASELINE=0
BIN=""
UPLOAD_TIMEOUT=900
IDLE=1
KEEP_STORE=0
SCENARIO=exo
die_usage() { echo "lifelong_bench.sh: $*" >&2; echo "see --help" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --walks) [ $# -ge 2 ] || die_usage "--walks needs a value"; WALKS=$2; shift 2 ;;
    --seeds) [ $# -ge 2 ] || die_usage "--seeds needs a value"; SEEDS=$2; shift 2 ;;
    --work) [ $# -ge 2 ] || die_usage "--work needs a value"; WORK=$2; shift 2 ;;
    --bin) [ $# -ge 2 ] || die_usage "--bin needs a value"; BIN=$2; shift 2 ;;
    --upload-timeout) [ $# -ge 2 ] || die_usage "--upload-timeout needs a value"; UPLOAD_TIMEOUT=$2; shift 2 ;;
    --idle) [ $# -ge 2 ] || die_usage "--idle needs a value"; IDLE=$2; shift 2 ;;
    --baseline) BASELINE=1; shift ;;
    --keep-store) KEEP_STORE=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
done
if ! [[ "$WALKS" =~ ^[0-9]+$ ]] || [ "$WALKS" -lt 1 ]; then die_usage "--walks must be a positive integer"; fi
if ! [[ "$UPLOAD_TIMEOUT" =~ ^[0-9]+$ ]] || [ "$UPLOAD_TIMEOUT" -lt 1 ]; then
  die_usage "--upload-timeout must be a positive integer"
fi
[[ "$IDLE" =~ ^[0-9]+(\.[0-9]+)?$ ]] || die_usage "--idle must be a number of seconds"
for s in $SEEDS; do [[ "$s" =~ ^[0-9]+$ ]] || die_usage "seed '$s' is not a non-negative integer"; done
[ -n "${SEEDS// /}" ] || die_usage "--seeds is empty"
WORK=$(realpath -m -- "$WORK")
[ -z "$BIN" ] || BIN=$(realpath -m -- "$BIN")

cd "$(dirname "$(realpath -- "$0")")/../.."
ROOT=$(pwd)
if [ -z "$BIN" ]; then BIN=$(realpath -m -- "${EXOMAP_BUILD_DIR:-build}/bin"); fi
for b in exomapd exomap exomap-sim; do
  if [ ! -x "$BIN/$b" ]; then
    echo "lifelong_bench.sh: $BIN/$b is missing; build first (./deploy/build.sh) or pass --bin" >&2
    exit 1
  fi
done
mkdir -p "$WORK/walks"

# ---- the daemon (one at a time; stopped on exit) ----
DAEMON_PID=""
ADDR=""
stop_daemon() {
  if [ -n "$DAEMON_PID" ] && kill -0 "$DAEMON_PID" 2>/dev/null; then
    kill -TERM "$DAEMON_PID" 2>/dev/null || true
    for _ in $(seq 150); do kill -0 "$DAEMON_PID" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$DAEMON_PID" 2>/dev/null; then
      echo "exomapd $DAEMON_PID did not stop within 15 s of SIGTERM; killing it" >&2
      kill -KILL "$DAEMON_PID" 2>/dev/null || true
    fi
    wait "$DAEMON_PID" 2>/dev/null || true
  fi
  DAEMON_PID=""
  ADDR=""
}
RUN_DIRS=()
on_exit() {
  stop_daemon
  if [ "$KEEP_STORE" = 0 ]; then
    for d in "${RUN_DIRS[@]+"${RUN_DIRS[@]}"}"; do rm -f "$d/exomap.db" "$d/exomap.db-wal" "$d/exomap.db-shm"; done
  fi
}
trap on_exit EXIT
trap 'exit 130' INT TERM

# start_daemon CONFIG STORE LOG OUT: 0 with DAEMON_PID and ADDR set, 1 when it exited
# (its stderr is in LOG), 3 when it printed no address within 60 s.
start_daemon() {
  local cfg=$1 store=$2 log=$3 out=$4 i
  : >"$out"
  "$BIN/exomapd" --store "$store" --listen 127.0.0.1:0 --config "$cfg" >"$out" 2>"$log" &
  DAEMON_PID=$!
  for i in $(seq 600); do
    ADDR=$(sed -n 's/^listening on //p' "$out" | head -n1)
    if [ -n "$ADDR" ]; then
      case "$ADDR" in
        127.0.0.1:*) return 0 ;;
        *) echo "exomapd listens on '$ADDR', not on 127.0.0.1; stopping it" >&2; stop_daemon; return 1 ;;
      esac
    fi
    if ! kill -0 "$DAEMON_PID" 2>/dev/null; then
      wait "$DAEMON_PID" 2>/dev/null || true
      DAEMON_PID=""
      return 1
    fi
    sleep 0.1
  done
  stop_daemon
  return 3
}
cli() { "$BIN/exomap" --server "$ADDR" "$@"; }

# ---- header ----
now() { date +%s.%N; }
mem_total=$(free -g | awk '/^Mem:/ {print $2}')
cpu_model=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n1)
commit=$(git -C "$ROOT" log -1 --format=%h 2>/dev/null || echo unknown)
dirty=$(git -C "$ROOT" status --porcelain --untracked-files=no 2>/dev/null | wc -l || echo 0)
echo "# exomap lifelong benchmark"
echo "command: $COMMAND_LINE"
echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)   commit: $commit$([ "$dirty" -gt 0 ] && echo " (+$dirty modified tracked files)")"
echo "machine: nproc $(nproc), ${cpu_model:-unknown CPU}, ${mem_total} GiB RAM (free -g total), load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "binaries: $BIN (exomapd built $(date -u -r "$BIN/exomapd" +%Y-%m-%dT%H:%M:%SZ))   work: $WORK"
echo "scenario: $SCENARIO, seeds: $SEEDS, walks: $WALKS"
echo

# ---- the walks: simulated once per seed, cached in WORK/walks/exo-seed-N ----
W_SEED=(); W_DIR=(); W_NAME=(); W_ID=(); W_DUR=(); W_VERT=()
walk_duration() {  # DIR: last vertex timestamp - first (vertex_times.csv), or n/a
  if [ -f "$1/vertex_times.csv" ]; then
    awk -F, 'NR > 1 && NF == 2 { t = $2 + 0; if (n == 0 || t < lo) lo = t; if (n == 0 || t > hi) hi = t; n++ }
             END { if (n > 0) printf "%.1f", hi - lo; else print "n/a" }' "$1/vertex_times.csv"
  else
    echo "n/a"
  fi
}
bundle_id() { sed -n 's/^id: *//p' "$1/session.yaml" | tr -d '"'"'"' \r' | head -n1; }
for seed in $SEEDS; do
  [ "${#W_DIR[@]}" -lt "$WALKS" ] || break
  sdir="$WORK/walks/$SCENARIO-seed-$seed"
  if [ -f "$sdir/scenario.json" ]; then
    echo "walks of seed $seed: cached in $sdir"
  else
    echo "walks of seed $seed: simulating into $sdir ..."
    rm -rf "$sdir.partial"
    t0=$(now)
    if ! "$BIN/exomap-sim" scenario "$SCENARIO" --seed "$seed" --out "$sdir.partial" >"$WORK/walks/sim-seed-$seed.log" 2>&1; then
      echo "lifelong_bench.sh: exomap-sim failed for seed $seed:" >&2
      cat "$WORK/walks/sim-seed-$seed.log" >&2
      exit 1
    fi
    rm -rf "$sdir"
    mv "$sdir.partial" "$sdir"
    echo "  simulated in $(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.0f", b - a }') s"
  fi
  # Walks in scenario order: the "dir" entries of scenario.json.
  for d in $(sed -n 's/^ *"dir": *"\([^"]*\)".*/\1/p' "$sdir/scenario.json"); do
    [ "${#W_DIR[@]}" -lt "$WALKS" ] || break
    b="$sdir/$d"
    W_SEED+=("$seed"); W_DIR+=("$b")
    W_NAME+=("$(sed -n 's/^name: *//p' "$b/session.yaml" | head -n1 | sed 's/^"\(.*\)"$/\1/')")
    W_ID+=("$(bundle_id "$b")")
    W_DUR+=("$(walk_duration "$b")")
    W_VERT+=("$(grep -c '^VERTEX_SE3:QUAT' "$b/graph.g2o" || true)")
  done
done
N=${#W_DIR[@]}
if [ "$N" -lt "$WALKS" ]; then
  echo "lifelong_bench.sh: seeds '$SEEDS' give only $N walks, fewer than --walks $WALKS; add seeds" >&2
  exit 1
fi

# Two walks with the same session id would be stored once (same content: already_stored) or
# refused (ALREADY_EXISTS). The simulator derives the id from scenario, seed and index, so
# they should differ; if not, give the later one a new id derived from its seed and folder.
declare -A SEEN_ID=()
collisions=0
for ((i = 0; i < N; i++)); do
  id=${W_ID[$i]}
  if [ -n "${SEEN_ID[$id]+x}" ]; then
    collisions=$((collisions + 1))
    h=$(printf 'lifelong-bench/%s/%s' "${W_SEED[$i]}" "${W_DIR[$i]##*/}" | md5sum | cut -c1-32)
    new="${h:0:8}-${h:8:4}-4${h:13:3}-8${h:17:3}-${h:20:12}"
    echo "WARNING: walk $((i + 1)) (${W_DIR[$i]}) has the session id $id of walk ${SEEN_ID[$id]};" \
      "rewriting its session.yaml id to $new"
    sed -i "s/^id: .*/id: \"$new\"/" "${W_DIR[$i]}/session.yaml"
    W_ID[$i]=$new
    id=$new
  fi
  SEEN_ID[$id]=$((i + 1))
done
[ "$collisions" -eq 0 ] && echo "session ids: all $N distinct"
echo "walks: $N ($(printf '%s\n' "${W_VERT[@]}" | awk '{ s += $1 } END { print s }') vertices in all)"
echo

# ---- one run: fresh store, every walk in order ----
# Per walk i (0-based), filled by run_mode: R_*[i]; stage names in order of appearance: STAGES.
STAGES=()
declare -A LAYER=()
R_UPLOAD=(); R_STATE=(); R_VERSION=(); R_EDGES=(); R_MERGE=(); R_LAYERS=(); R_REFOLD=(); R_RSS=(); R_HWM=()
R_STORE=(); R_TOHEAD=(); R_FOLDED=(); R_RAYS=(); R_CACHE=()
declare -A SUMMARY=()

fmt_table() {  # TSV on stdin -> aligned columns
  awk -F'\t' '{ for (i = 1; i <= NF; i++) { c[NR, i] = $i; if (length($i) > w[i]) w[i] = length($i) } if (NF > nf) nf = NF }
    END { for (r = 1; r <= NR; r++) { line = ""; for (i = 1; i <= nf; i++) line = line sprintf(i < nf ? "%-" w[i] "s  " : "%s", c[r, i]); print line } }'
}

contains_stage() { local s; for s in "${STAGES[@]+"${STAGES[@]}"}"; do [ "$s" = "$1" ] && return 0; done; return 1; }

# parse_layers I LOGLINE: the "<word> <number> s" pairs after "voxels" -> LAYER[I:word].
parse_layers() {
  local i=$1 line=$2 word value total=0
  local rest=${line#*voxels}
  while read -r word value; do
    [ -n "$word" ] || continue
    contains_stage "$word" || STAGES+=("$word")
    LAYER["$i:$word"]=$value
    total=$(awk -v a="$total" -v b="$value" 'BEGIN { printf "%.2f", a + b }')
  done < <(grep -oE '[A-Za-z_]+ [0-9]+(\.[0-9]+)? s([^A-Za-z0-9_]|$)' <<<"$rest" | sed -E 's/ s([^A-Za-z0-9_]|$)//' || true)
  R_LAYERS[$i]=$total
  if grep -q 're-folded\|sessions moved' <<<"$line"; then R_REFOLD[$i]=yes; else R_REFOLD[$i]=no; fi
  # Optional extras of the line (absent in older builds): "N sessions folded",
  # "session octrees: ... N built from rays, cache N MB".
  R_FOLDED[$i]=$(grep -oE '[0-9]+ sessions? folded' <<<"$line" | head -n1 | cut -d' ' -f1 || true)
  R_RAYS[$i]=$(grep -oE '[0-9]+ built from rays' <<<"$line" | head -n1 | cut -d' ' -f1 || true)
  R_CACHE[$i]=$(grep -oE 'cache [0-9]+ MB' <<<"$line" | head -n1 | cut -d' ' -f2 || true)
}

# log_time LINE: the spdlog timestamp at the start of a daemon log line as Unix seconds.
log_time() { date -d "$(cut -d' ' -f1 <<<"$1")" +%s.%3N 2>/dev/null || true; }

# Waits up to 10 s for a line matching the fixed string $2 in log $1; prints the last one.
wait_log_line() {
  local log=$1 pattern=$2 line="" _
  for _ in $(seq 50); do
    line=$(grep -F -- "$pattern" "$log" | tail -n1 || true)
    [ -n "$line" ] && break
    sleep 0.2
  done
  printf '%s' "$line" | sed 's/\x1b\[[0-9;]*m//g'
}

run_mode() {  # MODE EXTRA_CONFIG_LINE -> fills R_*, writes WORK/lifelong_MODE.csv; 0 when all walks merged or disconnected
  local mode=$1 extra=$2
  local rdir="$WORK/run-$mode" i
  rm -rf "$rdir"
  mkdir -p "$rdir/uploads"
  RUN_DIRS+=("$rdir")
  local cfg="$rdir/config.yaml" log="$rdir/exomapd.log" out="$rdir/exomapd.out"
  {
    echo "# written by tests/bench/lifelong_bench.sh (mode $mode)"
    echo "log_level: info"
    echo "shutdown_grace_seconds: 5"
    [ -z "$extra" ] || echo "$extra"
  } >"$cfg"
  STAGES=(); LAYER=()
  R_UPLOAD=(); R_STATE=(); R_VERSION=(); R_EDGES=(); R_MERGE=(); R_LAYERS=(); R_REFOLD=(); R_RSS=(); R_HWM=()
  R_STORE=(); R_TOHEAD=(); R_FOLDED=(); R_RAYS=(); R_CACHE=()
  local rc=0
  start_daemon "$cfg" "$rdir/exomap.db" "$log" "$out" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "[$mode] exomapd did not start (see $log):" >&2
    tail -n 20 "$log" >&2
    return 1
  fi
  echo "== run '$mode': exomapd pid $DAEMON_PID on $ADDR, store $rdir/exomap.db, log $log"
  local ok=1
  for ((i = 0; i < N; i++)); do
    local b=${W_DIR[$i]} up="$rdir/uploads/$((i + 1)).json" uperr="$rdir/uploads/$((i + 1)).err"
    local t0 t1 urc=0
    t0=$(now)
    timeout "$UPLOAD_TIMEOUT" "$BIN/exomap" --server "$ADDR" upload "$b" --wait --json >"$up" 2>"$uperr" || urc=$?
    t1=$(now)
    R_UPLOAD[$i]=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
    local state version edges
    state=$(sed -n 's/^ *"state": *"\([^"]*\)".*/\1/p' "$up" | head -n1)
    version=$(sed -n 's/^ *"map_version": *\([0-9-]*\).*/\1/p' "$up" | head -n1)
    edges=$(sed -n 's/^ *"inter_session_edges": *\([0-9-]*\).*/\1/p' "$up" | head -n1)
    if [ "$urc" -eq 124 ]; then state="timeout"; fi
    [ -n "$state" ] || state="error"
    R_STATE[$i]=$state; R_VERSION[$i]=${version:--}; R_EDGES[$i]=${edges:--}
    R_MERGE[$i]="-"; R_LAYERS[$i]="-"; R_REFOLD[$i]="-"; R_STORE[$i]="-"; R_TOHEAD[$i]="-"
    R_FOLDED[$i]=""; R_RAYS[$i]=""; R_CACHE[$i]=""
    if [ "$state" = merged ] || [ "$state" = disconnected ]; then
      local lline sline
      lline=$(wait_log_line "$log" "map layers of version $version:")
      if [ -n "$lline" ]; then
        parse_layers "$i" "$lline"
      else
        echo "[$mode] walk $((i + 1)): no 'map layers of version $version:' line in $log" >&2
      fi
      sline=$(wait_log_line "$log" "session ${W_ID[$i]} $state into map version")
      R_MERGE[$i]=$(grep -oE 'total [0-9]+(\.[0-9]+)? s' <<<"$sline" | tail -n1 | awk '{ print $2 }' || true)
      [ -n "${R_MERGE[$i]}" ] || R_MERGE[$i]="-"
      # Split upload->head at the daemon's "session ID 'NAME' stored" line: streaming and
      # storing before it, queue + features + merge + layers + commit after it.
      local stline ts ta
      stline=$(grep -F -- "session ${W_ID[$i]} '" "$log" | grep -F "' stored (" | tail -n1 || true)
      ts=$(log_time "$stline"); ta=$(log_time "$sline")
      if [ -n "$stline" ] && [ -n "$sline" ] && [ -n "$ts" ] && [ -n "$ta" ]; then
        R_TOHEAD[$i]=$(awk -v a="$ts" -v b="$ta" 'BEGIN { printf "%.1f", b - a }')
        R_STORE[$i]=$(awk -v u="${R_UPLOAD[$i]}" -v h="${R_TOHEAD[$i]}" 'BEGIN { printf "%.1f", u - h }')
      fi
    else
      ok=0
      echo "[$mode] walk $((i + 1)) ${W_DIR[$i]}: upload exit $urc, state $state: $(tr '\n' ' ' <"$uperr" | cut -c1-300) $(sed -n 's/^ *"reason": *"\(.*\)",*$/\1/p' "$up" | head -n1)" >&2
    fi
    # A failed upload may mean the daemon is gone or shutting down (a signal from outside
    # the benchmark, a crash): then stop the run rather than time nothing.
    if [ "$ok" = 0 ] && kill -0 "$DAEMON_PID" 2>/dev/null &&
      ! timeout 20 "$BIN/exomap" --server "$ADDR" health >/dev/null 2>&1; then
      echo "[$mode] exomapd (pid $DAEMON_PID) no longer serves after walk $((i + 1))" >&2
      sleep 6
    fi
    if ! kill -0 "$DAEMON_PID" 2>/dev/null || ! timeout 20 "$BIN/exomap" --server "$ADDR" health >/dev/null 2>&1; then
      local sig
      sig=$(grep -o 'received signal [0-9]*' "$log" | tail -n1 || true)
      echo "[$mode] exomapd died or stopped serving during walk $((i + 1))${sig:+ (its log: $sig, not sent by this script)}; last log lines:" >&2
      tail -n 20 "$log" >&2
      stop_daemon
      R_RSS[$i]="-"; R_HWM[$i]="-"
      N_DONE=$((i + 1))
      write_results "$mode"
      return 1
    fi
    sleep "$IDLE"
    R_RSS[$i]=$(awk '/^VmRSS:/ { printf "%.0f", $2 / 1024 }' "/proc/$DAEMON_PID/status" 2>/dev/null || echo "-")
    R_HWM[$i]=$(awk '/^VmHWM:/ { printf "%.0f", $2 / 1024 }' "/proc/$DAEMON_PID/status" 2>/dev/null || echo "-")
    local stages_text="" s
    for s in "${STAGES[@]+"${STAGES[@]}"}"; do
      [ -z "${LAYER[$i:$s]+x}" ] || stages_text+=" $s ${LAYER[$i:$s]}"
    done
    echo "[$mode] walk $((i + 1))/$N '${W_NAME[$i]}' seed ${W_SEED[$i]}: $state (version ${R_VERSION[$i]}), upload->head ${R_UPLOAD[$i]} s (store ${R_STORE[$i]} + to head ${R_TOHEAD[$i]}) for a ${W_DUR[$i]} s walk; merge ${R_MERGE[$i]} s; layers${stages_text:- -} s; re-folded ${R_REFOLD[$i]}; RSS ${R_RSS[$i]} MB"
    if [ "$state" = timeout ]; then
      echo "[$mode] upload of walk $((i + 1)) exceeded $UPLOAD_TIMEOUT s; stopping this run (later timings would be meaningless)" >&2
      N_DONE=$((i + 1))
      write_results "$mode"
      stop_daemon
      return 1
    fi
  done
  N_DONE=$N
  write_results "$mode"
  compare_exports "$mode" "$rdir"
  stop_daemon
  [ "$ok" = 1 ]
}

# Table, CSV and summary of the walks run so far (N_DONE).
write_results() {
  local mode=$1 csv="$WORK/lifelong_$1.csv" i s
  local header="walk	seed	session	session_id	vertices	walk_s	upload_head_s	ratio	store_s	to_head_s	state	version	edges	merge_s"
  for s in "${STAGES[@]+"${STAGES[@]}"}"; do header+="	${s}_s"; done
  header+="	layers_s	refolded	folded	from_rays	cache_mb	rss_mb	hwm_mb"
  local tsv="$WORK/run-$mode/table.tsv"
  echo "$header" >"$tsv"
  for ((i = 0; i < N_DONE; i++)); do
    local ratio
    ratio=$(awk -v u="${R_UPLOAD[$i]}" -v d="${W_DUR[$i]}" 'BEGIN { if (d + 0 > 0) printf "%.2f", u / d; else print "-" }')
    local row="$((i + 1))	${W_SEED[$i]}	${W_NAME[$i]}	${W_ID[$i]}	${W_VERT[$i]}	${W_DUR[$i]}	${R_UPLOAD[$i]}	$ratio	${R_STORE[$i]}	${R_TOHEAD[$i]}	${R_STATE[$i]}	${R_VERSION[$i]}	${R_EDGES[$i]}	${R_MERGE[$i]}"
    for s in "${STAGES[@]+"${STAGES[@]}"}"; do row+="	${LAYER[$i:$s]:--}"; done
    row+="	${R_LAYERS[$i]}	${R_REFOLD[$i]}	${R_FOLDED[$i]:--}	${R_RAYS[$i]:--}	${R_CACHE[$i]:--}	${R_RSS[$i]:--}	${R_HWM[$i]:--}"
    echo "$row" >>"$tsv"
  done
  tr '\t' ',' <"$tsv" >"$csv"
  echo
  echo "== per walk, mode '$mode' (times in s, memory in MB; also $csv)"
  # The id column is in the CSV only; the table stays readable.
  cut -f1-3,5- "$tsv" | fmt_table
  # Summary.
  local sum
  sum=$(awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    {
      n++; up[n] = $col["upload_head_s"]; st[n] = $col["state"]; rss[n] = $col["rss_mb"]; name[n] = $col["session"]
      r = $col["ratio"]
      if (r != "-" && r + 0 > maxr) { maxr = r + 0; maxw = n }
      tot += up[n]
    }
    END {
      m = 0; for (i = 1; i <= n; i++) if (st[i] == "merged" || st[i] == "disconnected") m++
      printf "walks uploaded: %d (%d merged or disconnected), total upload->head %.0f s\n", n, m, tot
      if (maxw) printf "max upload->head / walk duration: %.2f (walk %d)\n", maxr, maxw
      if (n >= 2 && up[2] > 0) {
        printf "walk #%d time / walk #2 time: %.1f s / %.1f s = %.2f", n, up[n], up[2], up[n] / up[2]
        if (st[n] != "merged" || st[2] != "merged") printf "  (NOT MEANINGFUL: walk #2 %s, walk #%d %s)", st[2], n, st[n]
        printf "\n"
      }
      printf "RSS at walk 5: %s; at walk %d (last): %s MB\n", (n >= 5 ? rss[5] " MB" : "n/a"), n, rss[n]
      # The same walk (session name) on its first and its last upload: like for like.
      line = ""
      for (i = 1; i <= n; i++) if (!(name[i] in first)) { first[name[i]] = i; order[++k] = name[i] }
      for (i = 1; i <= n; i++) last[name[i]] = i
      for (j = 1; j <= k; j++) {
        a = first[order[j]]; b = last[order[j]]
        if (a != b && up[a] > 0) line = line sprintf("%s%s #%d %.1f s -> #%d %.1f s (%.2f)", (line == "" ? "" : "; "), order[j], a, up[a], b, up[b], up[b] / up[a])
      }
      if (line != "") printf "same walk, first vs last upload: %s\n", line
      m = 0; for (i = 1; i <= n; i++) if (st[i] != "merged") m++
      printf "walks not merged: %d", m
      if (m) { printf " ("; sep = ""; for (i = 1; i <= n; i++) if (st[i] != "merged") { printf "%s#%d %s", sep, i, st[i]; sep = ", " } printf ")" }
      printf "\n"
    }' "$tsv")
  echo
  echo "== summary, mode '$mode'"
  echo "$sum"
  SUMMARY[$mode]=$sum
}

# Exports the final map and plans on it (while the daemon still runs); never fatal.
declare -A CLOUD_POINTS=() BT_BYTES=() BT_SHA=() PLAN_LEN=()
PLAN_LABELS="office workshop"
compare_exports() {
  local mode=$1 rdir=$2 msg
  echo
  echo "== final map, mode '$mode'"
  if msg=$(cli export cloud "$rdir/final.ply" 2>&1); then
    CLOUD_POINTS[$mode]=$(head -c 4096 "$rdir/final.ply" | grep -a -m1 '^element vertex' | awk '{ print $3 }' || true)
    echo "cloud: ${CLOUD_POINTS[$mode]:-?} occupied voxel centres ($msg)"
  else
    echo "cloud export failed: $msg"
  fi
  # Every version's change report, for the per-version comparison with the baseline.
  local v
  for v in "${R_VERSION[@]}"; do
    [[ "$v" =~ ^[0-9]+$ ]] || continue
    cli changes "$v" --out "$rdir/changes/v$v" >/dev/null 2>&1 ||
      echo "change report of version $v: export failed"
  done
  if msg=$(cli export octomap "$rdir/final.bt" 2>&1); then
    BT_BYTES[$mode]=$(stat -c %s "$rdir/final.bt")
    BT_SHA[$mode]=$(sha1sum "$rdir/final.bt" | cut -c1-12)
    echo "octomap: ${BT_BYTES[$mode]} bytes, sha1 ${BT_SHA[$mode]}"
  else
    echo "octomap export failed: $msg"
  fi
  # Start: the third vertex of the first walk (the first merged session fixes the map frame;
  # in exo this is the corridor's west end, on walked floor).
  local start
  start=$(awk '$1 == "VERTEX_SE3:QUAT" { n++; x = $3; y = $4; if (n == 3) exit } END { if (n) printf "%.2f,%.2f", x, y }' "${W_DIR[0]}/graph.g2o")
  local label pj len status
  for label in $PLAN_LABELS; do
    pj="$rdir/plan-$label.json"
    cli plan --from "$start" --to-label "$label" --json >"$pj" 2>"$pj.err" || true
    status=$(sed -n 's/^ *"status": *"\([^"]*\)".*/\1/p' "$pj" | head -n1)
    len=$(sed -n 's/^ *"length": *\([0-9.eE+-]*\).*/\1/p' "$pj" | head -n1)
    if [ -n "$status" ]; then
      local places
      places=$(tr -d '\n ' <"$pj" | sed -n 's/.*"places":\[\([^]]*\)\].*/\1/p' | tr -d '"' | sed 's/,/ -> /g')
      if [[ "$status" =~ ^(ok|OK|PLAN_STATUS_OK)$ ]]; then
        PLAN_LEN[$mode:$label]=$(awk -v l="$len" 'BEGIN { printf "%.2f m", l }')
        echo "plan from $start to label '$label': $status, ${PLAN_LEN[$mode:$label]}${places:+, passes $places}"
      else
        PLAN_LEN[$mode:$label]="$status"
        echo "plan from $start to label '$label': $status ($(sed -n 's/^ *"message": *"\(.*\)",*$/\1/p' "$pj" | head -n1))"
      fi
    else
      PLAN_LEN[$mode:$label]="failed"
      echo "plan from $start to label '$label' failed: $(tr '\n' ' ' <"$pj.err" | cut -c1-300)"
    fi
  done
}

# Each version's added and removed voxels in the two runs, side by side: the counts and how
# many of the default run's lie beyond one voxel of the baseline's (voxel_overlap.py).
compare_change_reports() {
  echo
  echo "== change reports per version: default vs full_replay"
  local dir v kind line
  for dir in $(printf '%s\n' "$WORK"/run-default/changes/v* | sort -V); do
    [ -d "$dir" ] || continue
    v=${dir##*/v}
    for kind in added removed; do
      local a="$dir/$kind.ply" b="$WORK/run-full_replay/changes/v$v/$kind.ply"
      if [ -f "$a" ] && [ -f "$b" ]; then
        line=$(python3 tests/bench/voxel_overlap.py --brief --names default full_replay "$a" "$b")
        echo "version $v $kind: $line"
      fi
    done
  done
}

# ---- the runs ----
REPLAY_OK=0
REPLAY_MSG=""
if [ "$BASELINE" = 1 ]; then
  # Does this exomapd know the key? An unknown key makes it exit at once with status 2.
  probe="$WORK/probe"
  rm -rf "$probe" && mkdir -p "$probe"
  printf 'log_level: info\nbenchmark_full_replay: true\n' >"$probe/config.yaml"
  prc=0
  start_daemon "$probe/config.yaml" "$probe/exomap.db" "$probe/exomapd.log" "$probe/exomapd.out" || prc=$?
  stop_daemon
  rm -rf "$probe"/exomap.db*
  if [ "$prc" -eq 0 ]; then
    REPLAY_OK=1
    echo "baseline: this exomapd accepts 'benchmark_full_replay: true'; the default run is followed by a full_replay run"
  else
    REPLAY_MSG="this exomapd refuses the config key 'benchmark_full_replay' ($(tr '\n' ' ' <"$probe/exomapd.log" | cut -c1-200)); the key is not in this build yet, so only the default mode is run"
    echo "BASELINE SKIPPED: $REPLAY_MSG"
  fi
  echo
fi

overall=0
run_mode default "" || overall=1

if [ "$BASELINE" = 1 ] && [ "$REPLAY_OK" = 0 ]; then
  echo
  echo "== baseline skipped: $REPLAY_MSG."
elif [ "$BASELINE" = 1 ]; then
  echo
  run_mode full_replay "benchmark_full_replay: true" || true
  echo
  echo "== baseline comparison: default (incremental layers) vs full_replay (re-fold everything)"
  for m in default full_replay; do
    echo "[$m] cloud points ${CLOUD_POINTS[$m]:-?}, octomap ${BT_BYTES[$m]:-?} bytes sha1 ${BT_SHA[$m]:-?}," \
      "plans: $(for l in $PLAN_LABELS; do printf '%s %s; ' "$l" "${PLAN_LEN[$m:$l]:-?}"; done)"
  done
  if [ -n "${BT_SHA[default]:-}" ] && [ "${BT_SHA[default]:-}" = "${BT_SHA[full_replay]:-}" ]; then
    echo "octomap files: identical"
  else
    echo "octomap files: differ (or one is missing)"
  fi
  if [ -f "$WORK/run-default/final.ply" ] && [ -f "$WORK/run-full_replay/final.ply" ]; then
    for a in default full_replay; do
      b=full_replay; [ "$a" = default ] || b=default
      if d=$("$BIN/exomap" eval map --map "$WORK/run-$a/final.ply" --gt "$WORK/run-$b/final.ply" 2>&1); then
        echo "distance of $a's voxels to $b's: $(head -n1 <<<"$d")"
      else
        echo "map-to-map distance $a -> $b failed: $d"
      fi
    done
    python3 tests/bench/voxel_overlap.py --names default full_replay \
      "$WORK/run-default/final.ply" "$WORK/run-full_replay/final.ply" ||
      echo "voxel overlap: voxel_overlap.py failed"
  fi
  compare_change_reports
  for m in default full_replay; do
    echo "[$m] $(grep '^walk #' <<<"${SUMMARY[$m]:-}" || echo 'no summary')"
    echo "[$m] $(grep '^walks uploaded' <<<"${SUMMARY[$m]:-}" || echo 'no summary')"
  done
fi
echo
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
exit "$overall"
