#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (unit and integration).
# Tests that need the real data beside the checkout (shared/data) skip with a message when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
./deploy/build.sh
# The importer tests' fixture bags are written by npm packages (tests/import/fixtures);
# without npm or the registry those tests skip with a message.
if command -v npm >/dev/null 2>&1; then
  npm ci --prefix tests/import/fixtures --no-audit --no-fund >/dev/null 2>&1 ||
    echo "test.sh: npm ci in tests/import/fixtures failed; the generated-bag tests will skip"
else
  echo "test.sh: npm not found; the generated-bag import tests will skip"
fi
BUILD_DIR=${EXOMAP_BUILD_DIR:-build}
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)"
