#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang in build-fuzz/ and runs each for a bounded time,
# then prints executions per second and coverage (libFuzzer's cov: edges and ft: features).
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 60)] [TARGET...]
# Without TARGETs: every motionq_fuzzer(...) target of fuzz/CMakeLists.txt. CI (.ci/run) runs
# each for a few seconds so that a fuzz target cannot stop building unseen; long runs find bugs.
# Environment: JOBS (default 2), BUILD_DIR (default build-fuzz).
#
# Seeds come from tests/data (AMC and BVH clips shortened to their first 3 frames, so each
# execution is fast) and from data/default_codebook.pb; they are regenerated on every run. The
# growing corpus stays in BUILD_DIR/corpus/. A crash leaves its input in BUILD_DIR/artifacts/TARGET/ and makes
# this script fail: turn it into a regression test under tests/ (see tests/data/regressions/).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(sed -n 's/^motionq_fuzzer(\([a-z0-9_]*\)).*/\1/p' fuzz/CMakeLists.txt)
fi
[ ${#targets[@]} -gt 0 ] || { echo "fuzz: no targets in fuzz/CMakeLists.txt" >&2; exit 1; }
build_dir="${BUILD_DIR:-build-fuzz}"
jobs="${JOBS:-2}"

CC=clang CXX=clang++ cmake -S . -B "$build_dir" -G Ninja \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O2 -g" \
  -DMOTIONQ_BUILD_FUZZERS=ON -DMOTIONQ_BUILD_TESTS=OFF -DMOTIONQ_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build_dir" -j"$jobs" --target "${targets[@]}"

# --- seeds -----------------------------------------------------------------------------------
seeds="$build_dir/seeds"
rm -rf "$seeds"
for target in "${targets[@]}" asf_reader_fuzzer amc_reader_fuzzer bvh_reader_fuzzer codebook_file_fuzzer; do
  mkdir -p "$seeds/$target"
done
cp tests/data/*.asf "$seeds/asf_reader_fuzzer/"
# AMC inputs start with 4 bytes choosing chunk sizes (see fuzz/amc_reader_fuzzer.cc): all zero
# means one chunk; otherwise small and uneven sizes, so lines and CRLF pairs split.
chunkings=('\x00\x00\x00\x00' '\x01\x02\x03\x05' '\x40\x11\xff\x07')
for amc in tests/data/*.amc; do
  i=0
  for chunking in "${chunkings[@]}"; do
    out="$seeds/amc_reader_fuzzer/$(basename "$amc" .amc)-$i"
    printf "$chunking" >"$out"
    # Header and frames 1-3: stop at the line holding only "4".
    sed -n '/^4\r\{0,1\}$/q;p' "$amc" >>"$out"
    i=$((i + 1))
  done
done
# BVH inputs start with the same 4 chunking bytes; the files are cut to their first 3 frames.
for bvh in tests/data/bvh/*.bvh; do
  i=0
  for chunking in "${chunkings[@]}"; do
    out="$seeds/bvh_reader_fuzzer/$(basename "$bvh" .bvh)-$i"
    printf "$chunking" >"$out"
    awk '/^Frames:/ { print "Frames: 3"; next } { print } /^Frame Time/ { data = 1; next }
         data && ++rows == 3 { exit }' "$bvh" >>"$out"
    i=$((i + 1))
  done
done
if [ -f data/default_codebook.pb ]; then
  cp data/default_codebook.pb "$seeds/codebook_file_fuzzer/default_codebook.pb"
fi
for dir in tests/data/regressions/*/; do
  [ -d "$dir" ] || continue
  target="$(basename "$dir")"
  [ -d "$seeds/$target" ] && cp "$dir"* "$seeds/$target/" 2>/dev/null || true
done

# --- runs ------------------------------------------------------------------------------------
summary=()
failed=0
for target in "${targets[@]}"; do
  corpus="$build_dir/corpus/$target"
  artifacts="$build_dir/artifacts/$target/"
  log="$build_dir/$target.log"
  mkdir -p "$corpus" "$artifacts"
  echo "fuzz: $target for ${seconds}s (log $log)"
  status=0
  "$build_dir/bin/$target" -max_total_time="$seconds" -print_final_stats=1 -timeout=30 \
    -rss_limit_mb=2048 -artifact_prefix="$artifacts" "$corpus" "$seeds/$target" \
    >"$log" 2>&1 || status=$?
  # The last status line: "#N<TAB><event> cov: E ft: F corp: C/S ..."
  last="$(grep -E '^#[0-9]+[[:space:]].*cov: ' "$log" | tail -1 || true)"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")"
  corp="$(sed -n 's/.* corp: \([0-9]*\/[0-9A-Za-z]*\).*/\1/p' <<<"$last")"
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")"
  verdict=ok
  if [ "$status" -ne 0 ]; then
    verdict="CRASH (exit $status, input in $artifacts)"
    failed=1
  fi
  summary+=("$(printf '%-22s %8ss %10s runs %7s exec/s  cov %6s  ft %6s  corpus %-10s %s' \
    "$target" "$seconds" "${runs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$verdict")")
done
echo
printf '%s\n' "${summary[@]}"
exit "$failed"
