#!/usr/bin/env bash
# seed_sweep.sh: do merges hold on seeds and upload orders nobody tuned them on?
#
# For each scenario and seed: simulates the scenario (exomap-sim, cached), then uploads its
# sessions through a real exomapd (127.0.0.1, fresh SQLite store, default config) in the
# scenario's listed order and in a shuffled order (a fixed permutation per seed), with
# `exomap upload --wait`, and reports per run: each session's final state (after every
# upload: a session disconnected at its turn may be linked by a later one), and the ATE of
# all sessions together against the simulator's truth (`exomap eval trajectory`), the ATE of
# the scenario's first listed session (E1, H_d1_a1) in that same alignment, and how far the
# map frame's anchor (the first vertex of the first session merged) moved between
# consecutive versions, at most (that session is exported after every upload).
# Then a summary per scenario: sessions merged with no manual step, the ATE's range, and
# the ATE's spread between the two orders of a seed.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: tests/bench/seed_sweep.sh [options]

Options:
  --scenarios "A B"   simulator scenarios (default "human exo")
  --seeds "S1 S2"     seeds of each scenario (default "13 14 15 31 32")
  --orders "O1 O2"    listed and/or shuffled (default "listed shuffled")
  --work DIR          simulated scenarios and runs (default /tmp/exomap-seed-sweep); reused
  --bin DIR           folder of exomapd, exomap, exomap-sim (default the repo's build/bin)
  -h, --help          this text

Does not build: run ./deploy/build.sh first. Output: a line per run and a summary on stdout,
WORK/sweep.tsv (columns: scenario, seed, order, merged, sessions, ate_m, first_ate_m,
anchor_shift_m, upload order). Exit status 0 when every run finished (whatever its
figures), 2 on usage.
EOF
}

SCENARIOS="human exo"
SEEDS="13 14 15 31 32"
ORDERS="listed shuffled"
WORK=/tmp/exomap-seed-sweep
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${EXOMAP_BUILD_DIR:-$REPO/build}/bin
while [ $# -gt 0 ]; do
  case "$1" in
    --scenarios) SCENARIOS=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    --orders) ORDERS=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "seed_sweep.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for tool in exomapd exomap exomap-sim; do
  [ -x "$BIN/$tool" ] || { echo "seed_sweep.sh: no $BIN/$tool; run ./deploy/build.sh" >&2; exit 2; }
done
mkdir -p "$WORK"

# The scenario's session folders in the order asked for, one per line.
session_dirs() {
  local scenario_dir=$1 order=$2 seed=$3
  python3 - "$scenario_dir/scenario.json" "$order" "$seed" <<'PY'
import json, random, sys
path, order, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
dirs = [s["dir"] for s in json.load(open(path))["sessions"]]
if order == "shuffled":
    random.Random(seed).shuffle(dirs)
print("\n".join(dirs))
PY
}

# start_daemon RUN_DIR, stop_daemon (and the EXIT trap that stops it).
source "$(dirname "$0")/bench_daemon.sh"

# The session id of a bundle folder.
session_id() {
  sed -n 's/^id: *//p' "$1/session.yaml" | tr -d '"'
}

# The largest move of the first pose (lowest time) between consecutive TUM files, in metres.
anchor_shift() {
  python3 - "$@" <<'PY'
import math, sys
def first(path):
    rows = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    return [float(v) for v in min(rows, key=lambda r: float(r[0]))[1:4]] if rows else None
anchors = [first(p) for p in sys.argv[1:]]
moves = [math.dist(a, b) for a, b in zip(anchors, anchors[1:]) if a and b]
print(f"{max(moves):.4f}" if moves else "nan")
PY
}

# Uploads one ordering of one seed and appends its line to sweep.tsv.
run_one() {
  local scenario=$1 seed=$2 order=$3
  local scenario_dir=$WORK/$scenario-seed-$seed run_dir=$WORK/run-$scenario-$seed-$order
  rm -rf "$run_dir"; mkdir -p "$run_dir"
  start_daemon "$run_dir"
  local exomap=("$BIN/exomap" --server "$DAEMON_ADDRESS") eval_args=() names=() anchors=()
  local anchor_id="" first_listed
  first_listed=$(session_dirs "$scenario_dir" listed "$seed" | sed -n 1p)
  for dir in $(session_dirs "$scenario_dir" "$order" "$seed"); do
    names+=("$dir")
    "${exomap[@]}" upload "$scenario_dir/$dir" --wait >>"$run_dir/uploads.log" 2>&1 || true
    # The map frame is the first merged session's: follow its first vertex version by version.
    local anchor_file=$run_dir/anchor.${#names[@]}.tum
    [ -n "$anchor_id" ] || anchor_id=$(session_id "$scenario_dir/$dir")
    if "${exomap[@]}" export poses --session "$anchor_id" "$anchor_file" >/dev/null 2>&1; then
      anchors+=("$anchor_file")
    elif [ ${#anchors[@]} -eq 0 ]; then
      anchor_id=""  # not merged: the next session may found the map frame
    fi
  done
  local first_index=-1
  for dir in "${names[@]}"; do
    local id
    id=$(session_id "$scenario_dir/$dir")
    if "${exomap[@]}" export poses --session "$id" "$run_dir/$dir.tum" >/dev/null 2>&1; then
      [ "$dir" = "$first_listed" ] && first_index=$((${#eval_args[@]} / 4))
      eval_args+=(--est "$run_dir/$dir.tum" --gt "$scenario_dir/$dir/ground_truth/poses.txt")
    fi
  done
  "${exomap[@]}" sessions list >"$run_dir/sessions.txt" 2>&1 || true
  stop_daemon
  local merged total ate=nan first_ate=nan anchor_moved=nan
  total=${#names[@]}
  merged=$(awk 'NR > 1 && $3 == "merged"' "$run_dir/sessions.txt" | wc -l)
  if [ ${#eval_args[@]} -gt 0 ]; then
    "$BIN/exomap" eval trajectory "${eval_args[@]}" --json >"$run_dir/eval.json" 2>/dev/null || true
    read -r ate first_ate < <(python3 - "$run_dir/eval.json" "$first_index" <<'PY'
import json, sys
try:
    j = json.load(open(sys.argv[1]))
except ValueError:
    print("nan nan"); sys.exit()
i = int(sys.argv[2])
first = j["sessions"][i]["ate_rmse"] if 0 <= i < len(j["sessions"]) else float("nan")
print(f"{j['ate_rmse']:.4f} {first:.4f}")
PY
    )
  fi
  [ ${#anchors[@]} -gt 1 ] && anchor_moved=$(anchor_shift "${anchors[@]}")
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$scenario" "$seed" "$order" "$merged" \
    "$total" "$ate" "$first_ate" "$anchor_moved" "${names[*]}" | tee -a "$WORK/sweep.tsv"
}

printf 'scenario\tseed\torder\tmerged\tsessions\tate_m\tfirst_ate_m\tanchor_shift_m\tupload order\n' |
  tee "$WORK/sweep.tsv"
for scenario in $SCENARIOS; do
  for seed in $SEEDS; do
    scenario_dir=$WORK/$scenario-seed-$seed
    if [ ! -f "$scenario_dir/scenario.json" ]; then
      "$BIN/exomap-sim" scenario "$scenario" --seed "$seed" --out "$scenario_dir" \
        >"$WORK/sim-$scenario-$seed.log" 2>&1
    fi
    for order in $ORDERS; do run_one "$scenario" "$seed" "$order"; done
  done
done

echo
echo "== summary"
python3 - "$WORK/sweep.tsv" <<'PY'
import csv, collections, math, sys
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
by = collections.defaultdict(list)
for r in rows:
    by[r["scenario"]].append(r)
for scenario, runs in by.items():
    merged = sum(int(r["merged"]) for r in runs)
    total = sum(int(r["sessions"]) for r in runs)
    ates = [float(r["ate_m"]) for r in runs if r["ate_m"] != "nan"]
    spread = collections.defaultdict(list)
    for r in runs:
        if r["ate_m"] != "nan":
            spread[r["seed"]].append(float(r["ate_m"]))
    spreads = [max(v) - min(v) for v in spread.values() if len(v) > 1]
    firsts = [float(r["first_ate_m"]) for r in runs if r["first_ate_m"] != "nan"]
    shifts = [float(r["anchor_shift_m"]) for r in runs if r["anchor_shift_m"] != "nan"]
    print(f"{scenario}: {merged}/{total} sessions merged over {len(runs)} runs; "
          f"ATE {min(ates):.3f}-{max(ates):.3f} m (median {sorted(ates)[len(ates)//2]:.3f})"
          + (f"; spread between orders up to {max(spreads):.3f} m" if spreads else "")
          + (f"; first listed session {min(firsts):.3f}-{max(firsts):.3f} m" if firsts else "")
          + (f"; anchor moved at most {max(shifts):.4f} m between versions" if shifts else ""))
PY
