#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (unit and integration).
# Tests that need real recorded data skip with a message naming the missing path when it is
# absent; they carry the ctest label `data` (tests/CMakeLists.txt, DATA_TESTS, which also
# writes where they look into BUILD/tests/data_dir.txt). When the data folder is there, a `data` test that skipped anyway fails the run:
# a silent skip would hide exactly the regression it is there to catch.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
./deploy/build.sh
# The importer tests' fixture bags are written by npm packages (tests/import/fixtures);
# without npm or the registry those tests (label `fixture_bags`) skip with a message.
fixture_bags=ok
if command -v npm >/dev/null 2>&1; then
  if ! npm ci --prefix tests/import/fixtures --no-audit --no-fund >/dev/null 2>&1; then
    echo "test.sh: npm ci in tests/import/fixtures failed; the generated-bag tests will skip"
    fixture_bags=missing
  fi
else
  echo "test.sh: npm not found; the generated-bag import tests will skip"
  fixture_bags=missing
fi
BUILD_DIR=${EXOMAP_BUILD_DIR:-build}
DATA_DIR=$(cat "$BUILD_DIR/tests/data_dir.txt")  # where the data tests look
junit="$(cd "$BUILD_DIR" && pwd)/ctest-junit.xml"
rm -f "$junit"
status=0
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" --output-junit "$junit" || status=$?

# Which `data` tests skipped: ctest's JUnit report marks each skipped test with <skipped>,
# and `ctest --show-only=json-v1` gives every test's labels.
data_tests="$BUILD_DIR/data-tests.json"
ctest --test-dir "$BUILD_DIR" --show-only=json-v1 -L '^data$' >"$data_tests"
/usr/bin/python3 - "$junit" "$data_tests" "$DATA_DIR" "$fixture_bags" <<'PY' || status=$((status == 0 ? 1 : status))
import json, os, sys
import xml.etree.ElementTree as ET

junit, listing, data_dir, fixture_bags = sys.argv[1:5]
labels = {}
for test in json.load(open(listing))["tests"]:
    for prop in test.get("properties", []):
        if prop["name"] == "LABELS":
            labels[test["name"]] = set(prop["value"])
if not os.path.exists(junit):
    sys.exit("test.sh: ctest wrote no JUnit report (%s); cannot tell which data tests ran" % junit)

def reason(case):  # the gtest message after "Skipped", else ctest's
    out = (case.findtext("system-out") or "").splitlines()
    for i, line in enumerate(out):
        if line.endswith(": Skipped") and i + 1 < len(out):
            return out[i + 1].strip()
    return case.find("skipped").get("message", "")

cases = [c for c in ET.parse(junit).getroot().iter("testcase") if c.get("name") in labels]
skipped = [(c.get("name"), reason(c)) for c in cases if c.find("skipped") is not None]
ran = [c for c in cases if c.get("status") == "run"]
if not os.path.isdir(data_dir):
    print("test.sh: %s is absent: %d of the %d `data` tests skipped" % (data_dir, len(skipped), len(labels)))
    sys.exit(0)
tolerated = [s for s in skipped if fixture_bags == "missing" and "fixture_bags" in labels[s[0]]]
wrong = [s for s in skipped if s not in tolerated]
for name, why in tolerated:
    print("test.sh: skipped without the fixture generator: %s: %s" % (name, why))
for name, why in wrong:
    print("test.sh: FAILED: %s skipped although %s exists: %s" % (name, data_dir, why))
if wrong:
    sys.exit("test.sh: %d `data` tests skipped with the data present" % len(wrong))
print("test.sh: %d of the %d `data` tests ran on %s, none skipped" % (len(ran), len(labels), data_dir))
PY
exit "$status"
