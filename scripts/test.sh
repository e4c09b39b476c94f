#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds motionq with AddressSanitizer and
# UndefinedBehaviorSanitizer in build-test/ and runs the whole test suite there. Any sanitizer
# report fails its test: UBSan does not recover, ASan aborts (leaks included). The benchmarks are
# built too, so they cannot break unseen, but ctest does not run them.
#
# Usage: scripts/test.sh [extra ctest args, e.g. -R Cli]
# Environment: JOBS (default: nproc), BUILD_DIR (default: build-test).
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir="${BUILD_DIR:-build-test}"
jobs="${JOBS:-$(nproc)}"

scripts/install-deps.sh
start=$(date +%s)
# -O1: fast enough to run, stacks still readable (test code itself gets -O0: cmake/motionq.cmake).
# -g1: line tables only, all a sanitizer report needs, and the compiles skip variable-location
# tracking.
cmake -S . -B "$build_dir" -G Ninja \
  -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DMOTIONQ_SANITIZE=address,undefined \
  -DMOTIONQ_BUILD_TESTS=ON \
  -DMOTIONQ_BUILD_BENCHMARKS=ON
cmake --build "$build_dir" -j"$jobs"
built=$(date +%s)

# suppressions: scripts/sanitizer-suppressions/ (third-party noise only, each entry explained).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
if [ -s scripts/sanitizer-suppressions/lsan.supp ]; then
  export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizer-suppressions/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
fi

status=0
ctest --test-dir "$build_dir" --output-on-failure -j"$jobs" "$@" || status=$?
end=$(date +%s)
echo "test: build $((built - start)) s, ctest $((end - built)) s"
exit "$status"
