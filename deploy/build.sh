#!/usr/bin/env bash
# Configures and builds exomap into build/ (binaries in build/bin/). Used by quickstart and test.
#   deploy/build.sh              everything: the tools, the test suite and the benchmarks
#   deploy/build.sh TARGET...    only these CMake targets (and what they need), e.g.
#                                `deploy/build.sh exomapd exomap exomap-sim` as quickstart does
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${EXOMAP_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE:-RelWithDebInfo} >/dev/null
if [ $# -gt 0 ]; then
  cmake --build "$BUILD_DIR" -j"$(nproc)" --target "$@"
else
  cmake --build "$BUILD_DIR" -j"$(nproc)"
fi
