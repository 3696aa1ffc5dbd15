#!/usr/bin/env bash
# deploy/exomapd.service must stay sandboxed (systemd-analyze's exposure score at most 2.0,
# where the first unit scored 8.3 "EXPOSED") and must still let exomapd write its store:
# the --store path lies in the unit's StateDirectory, the one place ProtectSystem=strict
# leaves writable. Exit 77 (skipped) only when this machine has no systemd-analyze.
set -euo pipefail
UNIT=${1:?usage: systemd_unit_test.sh PATH/TO/exomapd.service}
command -v systemd-analyze >/dev/null || { echo "systemd-analyze not installed: skipped"; exit 77; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$UNIT" "$work/exomapd.service"
report=$(systemd-analyze security --offline=yes --no-pager "$work/exomapd.service" 2>&1)
score=$(sed -n 's/.*Overall exposure level for exomapd.service: \([0-9.]*\).*/\1/p' <<<"$report")
[ -n "$score" ] || { echo "no exposure score in:"; echo "$report"; exit 1; }
echo "exposure score $score"
if ! awk -v s="$score" 'BEGIN { exit !(s <= 2.0) }'; then
  echo "FAIL: exposure $score > 2.0; the settings that cost most:"
  grep '✗' <<<"$report" | sort -t' ' -k1 | tail -n 15
  exit 1
fi

state_dir=$(sed -n 's/^StateDirectory=\(.*\)$/\1/p' "$UNIT")
store=$(sed -n 's/^ExecStart=.*--store \([^ ]*\).*$/\1/p' "$UNIT")
[ -n "$state_dir" ] || { echo "FAIL: no StateDirectory=: ProtectSystem=strict leaves no writable store"; exit 1; }
case "$store" in
  /var/lib/"$state_dir"/*) echo "store $store is in StateDirectory=$state_dir (writable)" ;;
  *) echo "FAIL: --store '$store' is outside /var/lib/$state_dir, which is read-only under ProtectSystem=strict"; exit 1 ;;
esac
