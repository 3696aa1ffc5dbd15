#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, docs/fuzzing.md) with clang, ASan and UBSan in their own
# build dir and runs each for a bounded time on a fresh copy of its seed corpus. Prints per
# target the executions and exec/s of libFuzzer's final stats; exits non-zero on any crash,
# leak, timeout, out-of-memory or UBSan report, keeping the input under BUILD/crashes/.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'EOF'
usage: deploy/fuzz.sh [--seconds N] [TARGET...]

  --seconds N   run each fuzzer for N seconds (default 60)
  TARGET        fuzzers to run (default all): bundle ply pcd g2o vocabulary dbow2_yaml upload_request

Installs what is missing (deploy/install-deps.sh --fuzz), configures EXOMAP_FUZZ_BUILD_DIR
(default build-fuzz) with clang++ and -DEXOMAP_FUZZ=ON, builds the fuzzers, writes the seed
corpora (fuzz_seeds) and runs each fuzzer under nice on BUILD/corpus/TARGET. Logs go to
BUILD/logs/TARGET.log, crashing inputs to BUILD/crashes/TARGET-*.
EOF
}

seconds=60
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="${2:?--seconds needs a number}"; shift 2 ;;
    --seconds=*) seconds="${1#*=}"; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
case "$seconds" in ''|*[!0-9]*) echo "fuzz.sh: --seconds wants a whole number" >&2; exit 2 ;; esac
[ ${#targets[@]} -gt 0 ] || targets=(bundle ply pcd g2o vocabulary dbow2_yaml upload_request)

./deploy/install-deps.sh --fuzz
BUILD=${EXOMAP_FUZZ_BUILD_DIR:-build-fuzz}

t0=$(date +%s)
nice -n 10 cmake -S . -B "$BUILD" -DEXOMAP_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ >/dev/null
nice -n 10 cmake --build "$BUILD" -j"$(nproc)" --target exomap_fuzzers
t1=$(date +%s)
echo "fuzz.sh: build $((t1 - t0)) s"

rm -rf "$BUILD/seeds"
"$BUILD/bin/fuzz_seeds" "$BUILD/seeds"
mkdir -p "$BUILD/crashes" "$BUILD/logs"

status=0
summary=()
for t in "${targets[@]}"; do
  bin="$BUILD/bin/fuzz_$t"
  [ -x "$bin" ] || { echo "fuzz.sh: no fuzzer $t" >&2; exit 2; }
  corpus="$BUILD/corpus/$t"
  rm -rf "$corpus"
  mkdir -p "$corpus"
  cp "$BUILD/seeds/$t"/* "$corpus/"
  log="$BUILD/logs/$t.log"
  rc=0
  nice -n 10 "$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$BUILD/crashes/$t-" "$corpus" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  # A sanitizer report with recovery left on would not stop libFuzzer: look for one too.
  if [ "$rc" -ne 0 ] || grep -qE '^(==[0-9]+==ERROR|SUMMARY: (Address|Undefined|Leak)Sanitizer)|runtime error:' "$log"; then
    status=1
    summary+=("$(printf '%-15s FAILED (exit %s): see %s and %s/crashes/%s-*' "$t" "$rc" "$log" "$BUILD" "$t")")
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -5 >&2 || true
  else
    summary+=("$(printf '%-15s %12s executions %8s exec/s  corpus %s files' "$t" "${runs:-?}" "${rate:-?}" \
      "$(find "$corpus" -type f | wc -l)")")
  fi
done

echo "fuzz.sh: ${seconds} s per fuzzer, build $((t1 - t0)) s, runs $(( $(date +%s) - t1 )) s"
printf '  %s\n' "${summary[@]}"
[ "$status" -eq 0 ] && echo "fuzz.sh: no crash, leak or UBSan report" || echo "fuzz.sh: FAILED" >&2
exit "$status"
