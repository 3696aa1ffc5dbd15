#!/usr/bin/env bash
# demo_sweep.sh: does the three-walk demo (paper Section IV-D, Fig. 5) hold on seeds nobody
# tuned it on?
#
# For each seed: simulates the planning demo (exomap-sim scenario planning-demo, cached),
# uploads its walks s1, s2, s3 one by one through a real exomapd (127.0.0.1, fresh SQLite
# store, default config) with `exomap upload --wait`, and after each plans the query of
# scenario.json (`exomap plan --json`). Then it reads, per seed: the three paths' lengths
# and the places they pass, the removed / added voxels of versions 2 and 3 (the daemon's
# "map layers of version N" line), and whether the footprint of the obstacle s2 adds and s3
# takes away (from the scenario's change files under sim/scenarios/) is free again in
# version 3's exported traversability grid (`exomap export elevation`).
#
# The footprint is placed in the map frame through the merged poses of the vertices near
# it (map_T_base of the export against the simulator's world_T_base), so the map frame's
# drift from the world does not move it off the obstacle's voxels. Of the footprint's open
# floor in version 1, which never saw the obstacle (cells free, PGM 254, with no blocked cell
# within 0.2 m: the obstacle spans the corridor, and a later walk's walls a few centimetres
# off the first walk's block bands along them that say nothing of the obstacle), the script
# prints the share blocked (PGM 0) in versions 2 and 3; "free" means at most 5 % in 3.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: tests/bench/demo_sweep.sh [options]

Options:
  --seeds "S1 S2"     seeds of the planning demo (default "1 2 3 4 5 6 7 8")
  --work DIR          simulated walks and runs (default /tmp/exomap-demo-sweep); walks reused
  --bin DIR           folder of exomapd, exomap, exomap-sim (default the repo's build/bin)
  --summarise-only    no runs: read the runs already in WORK again
  -h, --help          this text

Does not build: run ./deploy/build.sh first. Output: a line per seed and a summary on
stdout, WORK/demo_sweep.tsv; per run the daemon log, plans, exports in WORK/run-SEED/.
Exit status 0 when every run finished (whatever its figures), 2 on usage.
EOF
}

SEEDS="1 2 3 4 5 6 7 8"
RUN=1
WORK=/tmp/exomap-demo-sweep
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${EXOMAP_BUILD_DIR:-$REPO/build}/bin
SCENARIO_DEF=$REPO/sim/scenarios/planning-demo
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) SEEDS=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    --summarise-only) RUN=0; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "demo_sweep.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for tool in exomapd exomap exomap-sim; do
  [ -x "$BIN/$tool" ] || { echo "demo_sweep.sh: no $BIN/$tool; run ./deploy/build.sh" >&2; exit 2; }
done
python3 -c 'import yaml' 2>/dev/null ||
  { echo "demo_sweep.sh: needs python3-yaml (apt-get install python3-yaml)" >&2; exit 2; }
mkdir -p "$WORK"

# start_daemon RUN_DIR, stop_daemon (and the EXIT trap that stops it).
source "$(dirname "$0")/bench_daemon.sh"

# "X,Y" of the query's start or goal ($2) in scenario.json ($1).
query_point() {
  python3 -c 'import json, sys; p = json.load(open(sys.argv[1]))["query"][sys.argv[2]]
print(f"{p[0]:.5f},{p[1]:.5f}")' "$1" "$2"
}

# Uploads the walks of one seed, plans after each, exports what the summary reads.
run_one() {
  local seed=$1
  local scenario_dir=$WORK/sim-seed-$seed run_dir=$WORK/run-$seed
  rm -rf "$run_dir"; mkdir -p "$run_dir"
  start_daemon "$run_dir"
  local exomap=("$BIN/exomap" --server "$DAEMON_ADDRESS") from to version=0
  from=$(query_point "$scenario_dir/scenario.json" start)
  to=$(query_point "$scenario_dir/scenario.json" goal)
  for dir in $(python3 -c 'import json, sys
print(" ".join(s["dir"] for s in json.load(open(sys.argv[1]))["sessions"]))' \
    "$scenario_dir/scenario.json"); do
    "${exomap[@]}" upload "$scenario_dir/$dir" --wait >>"$run_dir/uploads.log" 2>&1 || true
    "${exomap[@]}" plan --from "$from" --to "$to" --json >"$run_dir/plan-$dir.json" 2>&1 || true
    local id
    id=$(sed -n 's/^id: *//p' "$scenario_dir/$dir/session.yaml" | tr -d '"')
    "${exomap[@]}" export poses --session "$id" "$run_dir/poses-$dir.tum" >/dev/null 2>&1 || true
    version=$((version + 1))
    "${exomap[@]}" export elevation --version "$version" "$run_dir/elevation-v$version" \
      >/dev/null 2>&1 || true
  done
  stop_daemon
}

# Prints the line of one seed's run (read from WORK/run-SEED) and appends it to the table.
summarise_one() {
  local seed=$1
  local sim=$WORK/sim-seed-$seed run=$WORK/run-$seed table=$WORK/demo_sweep.tsv
  python3 - "$sim" "$run" "$SCENARIO_DEF" "$seed" <<'PY' | tee -a "$table"
import json, math, os, re, sys
import yaml

scenario_dir, run_dir, definition, seed = sys.argv[1:5]
scenario = json.load(open(os.path.join(scenario_dir, "scenario.json")))
sessions = [s["dir"] for s in scenario["sessions"]]

def plan(session):
    try:
        return json.load(open(os.path.join(run_dir, f"plan-{session}.json")))
    except (OSError, ValueError):
        return {"status": "NO_ANSWER", "length": 0, "places": []}

def layer_counts():
    counts = {}
    for line in open(os.path.join(run_dir, "exomapd.log"), errors="replace"):
        m = re.search(r"map layers of version (\d+): (\d+) removed / (\d+) added", line)
        if m:
            counts[int(m.group(1))] = (int(m.group(2)), int(m.group(3)))
    return counts

def read_tum(path):
    poses = {}
    if not os.path.exists(path):
        return poses
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        t, x, y, z, qx, qy, qz, qw = map(float, line.split()[:8])
        poses[round(t, 3)] = (x, y, math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz)))
    return poses

def vanished_boxes():
    """Boxes one session's changes add and a later one's remove: world (cx, cy, yaw, sx, sy)."""
    spec = yaml.safe_load(open(os.path.join(definition, "scenario.yaml")))
    added, gone = {}, []
    for s in spec["sessions"]:
        if "changes" not in s:
            continue
        for c in yaml.safe_load(open(os.path.join(definition, s["changes"])))["changes"]:
            if c["op"] == "add" and c["object"]["kind"] in ("box", "table"):
                o = c["object"]
                added[o["name"]] = (o["position"][0], o["position"][1],
                                    math.radians(o.get("yaw", 0)), o["size"][0], o["size"][1])
            elif c["op"] == "remove" and c["name"] in added:
                gone.append(added[c["name"]])
    return gone

def map_from_world_near(cx, cy, radius=2.5):
    """map_T_world (yaw, tx, ty) averaged over merged vertices within radius of (cx, cy)."""
    s_sum = c_sum = 0.0
    pairs = []
    for s in sessions:
        est = read_tum(os.path.join(run_dir, f"poses-{s}.tum"))
        gt = read_tum(os.path.join(scenario_dir, s, "ground_truth", "poses.txt"))
        for t, (wx, wy, wyaw) in gt.items():
            if t in est and math.hypot(wx - cx, wy - cy) < radius:
                mx, my, myaw = est[t]
                d = myaw - wyaw
                s_sum += math.sin(d); c_sum += math.cos(d)
                pairs.append((wx, wy, mx, my))
    if not pairs:
        return None
    yaw = math.atan2(s_sum, c_sum)
    c, s = math.cos(yaw), math.sin(yaw)
    tx = sum(mx - (c * wx - s * wy) for wx, wy, mx, my in pairs) / len(pairs)
    ty = sum(my - (s * wx + c * wy) for wx, wy, mx, my in pairs) / len(pairs)
    return yaw, tx, ty

def read_grid(folder):
    """(width, height, pixels, resolution, origin) of a Nav2 trinary map, or None."""
    try:
        data = open(os.path.join(folder, "traversability.pgm"), "rb").read()
        meta = open(os.path.join(folder, "traversability.yaml")).read()
    except OSError:
        return None
    tokens, i = [], 0
    while len(tokens) < 4:
        while data[i:i + 1].isspace():
            i += 1
        if data[i:i + 1] == b"#":
            i = data.index(b"\n", i) + 1
            continue
        m = re.match(rb"(\S+)", data[i:])
        tokens.append(m.group(1)); i += m.end()
    w, h = int(tokens[1]), int(tokens[2])
    res = float(re.search(r"resolution:\s*([-\d.e]+)", meta).group(1))
    origin = [float(v) for v in re.search(r"origin:\s*\[([^\]]*)\]", meta).group(1).split(",")]
    return w, h, data[i + 1:i + 1 + w * h], res, origin

def footprint_cells(grid, box, map_T_world):
    """Indices into the grid's pixels of the cells whose centres lie inside the box."""
    w, h, _, res, origin = grid
    cx, cy, byaw, sx, sy = box
    yaw, tx, ty = map_T_world
    c, s = math.cos(yaw), math.sin(yaw)
    mcx, mcy, myaw = c * cx - s * cy + tx, s * cx + c * cy + ty, byaw + yaw
    reach = math.hypot(sx, sy) / 2
    cells = []
    for col in range(int((mcx - reach - origin[0]) / res), int((mcx + reach - origin[0]) / res) + 1):
        for row_up in range(int((mcy - reach - origin[1]) / res), int((mcy + reach - origin[1]) / res) + 1):
            px, py = origin[0] + (col + 0.5) * res - mcx, origin[1] + (row_up + 0.5) * res - mcy
            u = math.cos(myaw) * px + math.sin(myaw) * py
            v = -math.sin(myaw) * px + math.cos(myaw) * py
            if abs(u) <= sx / 2 and abs(v) <= sy / 2 and 0 <= col < w and 0 <= row_up < h:
                cells.append((h - 1 - row_up) * w + col)
    return cells

def open_floor(grid, cells, margin=0.2):
    """The cells free (254) in the grid with no blocked (0) cell within `margin` metres: a
    session's walls a few centimetres off another's make bands beside every wall that say
    nothing of an obstacle in the open."""
    w, h, pixels, res, _ = grid
    reach = int(round(margin / res))
    kept = []
    for i in cells:
        row, col = divmod(i, w)
        if pixels[i] != 254:
            continue
        if all(pixels[r * w + c] != 0
               for r in range(max(0, row - reach), min(h, row + reach + 1))
               for c in range(max(0, col - reach), min(w, col + reach + 1))):
            kept.append(i)
    return kept

def blocked_where_first_open(first, later, box, map_T_world):
    """Of the box's open-floor cells in `first`, the share blocked (0) in `later`; the grids
    share origin and resolution but may differ in size (a grid only grows)."""
    if first is None or later is None or map_T_world is None:
        return float("nan")
    cells = open_floor(first, footprint_cells(first, box, map_T_world))
    fw, fh, _, res, fo = first
    lw, lh, lpix, _, lo = later
    dc, dr = round((fo[0] - lo[0]) / res), round((lo[1] + lh * res - fo[1] - fh * res) / res)
    blocked = 0
    for i in cells:
        row, col = divmod(i, fw)
        if 0 <= row + dr < lh and 0 <= col + dc < lw:
            blocked += lpix[(row + dr) * lw + col + dc] == 0
    return blocked / len(cells) if cells else float("nan")

plans = [plan(s) for s in sessions]
first, second, third = plans[0], plans[1], plans[-1]
ok = lambda p: p.get("status") == "OK"
meeting = lambda p: "meeting_room" in p.get("places", [])
direct1 = ok(first) and not meeting(first)
rerouted = ok(second) and meeting(second) and second["length"] > first["length"] + 1.0
direct3 = (ok(third) and not meeting(third) and direct1 and
           abs(third["length"] - first["length"]) <= 0.1 * first["length"])
counts = layer_counts()
grids = [read_grid(os.path.join(run_dir, f"elevation-v{v}")) for v in range(1, len(sessions) + 1)]
shares = []  # per vanished box: of its open floor in version 1, the share blocked later
for box in vanished_boxes():
    near = map_from_world_near(box[0], box[1])
    shares.append([blocked_where_first_open(grids[0], g, box, near) for g in grids[1:]])
free = bool(shares) and all(b[-1] <= 0.05 for b in shares)

def describe(p):
    if not ok(p):
        return f"{p.get('status')}\t-"
    return f"{p['length']:.2f}\t{'+'.join(p.get('places', []))}"

def changes(v):
    r, a = counts.get(v, (-1, -1))
    return f"{r}\t{a}"

print("\t".join([seed, describe(first), describe(second), describe(third), changes(2),
                 changes(3), " ".join("/".join(f"{v:.2f}" for v in b) for b in shares),
                 "yes" if free else "no",
                 "yes" if direct1 and rerouted and direct3 else "no"]))
PY
}

printf 'seed\tlen1\tplaces1\tlen2\tplaces2\tlen3\tplaces3\tv2_removed\tv2_added\tv3_removed\tv3_added\tfootprint_blocked_v2/v3\tfootprint_free\tdirect_rerouted_direct\n' |
  tee "$WORK/demo_sweep.tsv"
for seed in $SEEDS; do
  scenario_dir=$WORK/sim-seed-$seed
  if [ "$RUN" = 1 ] && [ ! -f "$scenario_dir/scenario.json" ]; then
    "$BIN/exomap-sim" scenario planning-demo --seed "$seed" --out "$scenario_dir" \
      >"$WORK/sim-$seed.log" 2>&1
  fi
  if [ "$RUN" = 1 ]; then run_one "$seed"; fi
  summarise_one "$seed"
done

echo
echo "== summary"
python3 - "$WORK/demo_sweep.tsv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
good = [r["seed"] for r in rows if r["direct_rerouted_direct"] == "yes"]
free = [r["seed"] for r in rows if r["footprint_free"] == "yes"]
bad = [r["seed"] for r in rows if r["direct_rerouted_direct"] != "yes"]
def spread(key):
    vals = sorted(int(r[key]) for r in rows if int(r[key]) >= 0)
    return f"{vals[0]}-{vals[-1]}" if vals else "-"
print(f"direct / rerouted / direct on {len(good)} of {len(rows)} seeds"
      + (f" (not on {' '.join(bad)})" if bad else "")
      + f"; obstacle footprint free in the last version on {len(free)} of {len(rows)}; "
      f"v2 removed {spread('v2_removed')} added {spread('v2_added')}, "
      f"v3 removed {spread('v3_removed')} added {spread('v3_added')} voxels")
PY
