#!/usr/bin/env bash
# Installs every Debian 12 package motionq needs to build, test and run.
# Idempotent: does nothing when all packages are already present.
#
#   scripts/install-deps.sh               build and test (what scripts/test.sh and CI run)
#   scripts/install-deps.sh --build-only  build only (the container's build stage)
set -euo pipefail

packages=(
  cmake g++ ninja-build pkg-config
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libeigen3-dev libspdlog-dev libsqlite3-dev zlib1g-dev libzstd-dev libssl-dev
  libcpp-httplib-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev libtinyxml2-dev libcli11-dev
  python3-grpcio python3-grpc-tools
  openssl sqlite3
)
# Only the tests and CI need these: a real Prometheus scrapes the server in
# tests/server/prometheus_test; clang and its libFuzzer runtime build fuzz/ (scripts/fuzz.sh).
test_packages=(prometheus clang libclang-rt-14-dev)

case "${1:-}" in
  --build-only) ;;
  "") packages+=("${test_packages[@]}") ;;
  *)
    echo "usage: $0 [--build-only]" >&2
    exit 2
    ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
