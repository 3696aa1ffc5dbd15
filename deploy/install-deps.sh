#!/usr/bin/env bash
# Installs every Debian package that exomap's build, tests and benchmarks need.
# Idempotent: does nothing (and needs no network) when everything is already installed.
set -euo pipefail

PACKAGES=(
  # toolchain
  cmake g++ make pkg-config
  # gRPC and protobuf; find_package(gRPC CONFIG) needs protobuf-compiler-grpc
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc
  # algorithms
  libeigen3-dev libopencv-dev liboctomap-dev libceres-dev libompl-dev libembree-dev
  # OMPL needs these when installed with --no-install-recommends
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  # storage, logging, config, CLI, JSON, digests
  libsqlite3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libssl-dev zlib1g-dev
  # MCAP chunk decompression (bundle import of ROS 2 bags)
  libzstd-dev liblz4-dev
  # the daemon's allocator (returns freed octree memory to the system)
  libjemalloc-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
)

# The importer tests' fixture generator (tests/import/fixtures, npm packages) needs node and
# npm; any install of them will do (a NodeSource nodejs provides npm itself and conflicts
# with Debian's npm package), so Debian's are added only when neither command exists.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root or install sudo" >&2; exit 1; }
  SUDO="sudo"
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
