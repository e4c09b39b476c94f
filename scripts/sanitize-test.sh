#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/ and runs
# ctest there. Any sanitizer report fails the run (UBSan does not recover; ASan aborts).
#
# Usage: scripts/sanitize-test.sh [extra ctest args...]
# Environment: JOBS (default: nproc), BUILD_DIR (default: build-asan), CXX (default: c++).
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir="${BUILD_DIR:-build-asan}"
jobs="${JOBS:-$(nproc)}"
start=$(date +%s)

# -O1: fast enough to run, still readable stacks (test code itself gets -O0: cmake/motionq.cmake).
# -g1: line tables only, all a sanitizer report needs; full -g (variable locations) made the
# compiles 15-40% slower. Benchmarks are not run by ctest, so not built.
cmake -S . -B "$build_dir" -G Ninja \
  -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DMOTIONQ_SANITIZE=address,undefined \
  -DMOTIONQ_BUILD_TESTS=ON \
  -DMOTIONQ_BUILD_BENCHMARKS=OFF
cmake --build "$build_dir" -j"$jobs"
built=$(date +%s)

# detect_leaks: leaks are bugs too. abort_on_error gives a core-style stop that ctest records.
# suppressions: see scripts/sanitizer-suppressions/ (third-party noise only, each entry explained).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
if [ -s scripts/sanitizer-suppressions/lsan.supp ]; then
  export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizer-suppressions/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
fi

status=0
ctest --test-dir "$build_dir" --output-on-failure -j"$jobs" "$@" || status=$?
end=$(date +%s)
echo "sanitize-test: build $((built - start)) s, ctest $((end - built)) s, total $((end - start)) s"
exit "$status"
