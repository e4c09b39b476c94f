#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds motionq and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
# RelWithDebInfo's -O2 code with line tables only (-g1): backtraces keep file and line, and the
# compile skips variable-location tracking (measured: 20-45% of a file's compile time).
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG"
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
