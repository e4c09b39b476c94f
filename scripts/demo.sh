#!/usr/bin/env bash
# The main job: build motionq, start motionq-server on ./motionq.db, load the sample clips from
# tests/data, run queries and print the neighbours, then stop the server cleanly (SIGTERM: it
# finishes in-flight calls and closes the database).
#
#   scripts/demo.sh                 # as above; the database stays in ./motionq.db
#   scripts/demo.sh --keep-running  # leave the server running in the foreground (Ctrl-C stops it)
#
# Installs what is missing first (scripts/install-deps.sh), so it runs on a fresh Debian 12. Environment:
#   MOTIONQ_BUILD_DIR (default build), MOTIONQ_DB (default ./motionq.db),
#   MOTIONQ_LISTEN (default 127.0.0.1:50051).
# Uploading is idempotent, so running the demo twice on the same database stores nothing twice.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
build="${MOTIONQ_BUILD_DIR:-$root/build}"
db="${MOTIONQ_DB:-./motionq.db}"
listen="${MOTIONQ_LISTEN:-127.0.0.1:50051}"
keep_running=0
[ "${1:-}" = "--keep-running" ] && keep_running=1

echo "== dependencies"
"$root/scripts/install-deps.sh"

echo "== build ($build)"
# -g1: line tables only; backtraces keep file and line and the compiles skip variable locations.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" >/dev/null
cmake --build "$build" -j"$(nproc)" --target motionq-server motionq
server_bin="$build/bin/motionq-server"
motionq=("$build/bin/motionq" --server "$listen")

echo "== start motionq-server on $db, listening on $listen"
"$server_bin" --listen "$listen" --db "$db" --log-level info 2>motionq-server.log &
server_pid=$!
stop_server() {
  if kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid"
    wait "$server_pid" || true
  fi
}
trap stop_server EXIT

for _ in $(seq 1 100); do
  "${motionq[@]}" health >/dev/null 2>&1 && break
  if ! kill -0 "$server_pid" 2>/dev/null; then
    echo "motionq-server exited; its log:" >&2
    cat motionq-server.log >&2
    exit 1
  fi
  sleep 0.2
done
"${motionq[@]}" health

echo "== upload the sample clips (tests/data)"
labels="$(mktemp)"
trap 'rm -f "$labels"; stop_server' EXIT
# clip, category, skeleton (subject 141 has no ASF of its own: 07.asf reads it)
cat >"$labels" <<'TSV'
07_01.amc	walk	07.asf
07_02.amc	walk	07.asf
09_01.amc	run	09.asf
16_35.amc	run	16.asf
141_01.amc	run	07.asf
131_07.amc	jump	131.asf
TSV
"${motionq[@]}" upload-dir "$root/tests/data" --labels "$labels"

echo "== neighbours of a walk (07_01.amc as the example; DTW re-ranking of histogram candidates)"
"${motionq[@]}" search --asf "$root/tests/data/07.asf" --amc "$root/tests/data/07_01.amc" -k 5 \
  --rerank dtw-features
echo "== neighbours of a run (09_01.amc)"
"${motionq[@]}" search --asf "$root/tests/data/09.asf" --amc "$root/tests/data/09_01.amc" -k 5 \
  --rerank dtw-features
echo "== database"
"${motionq[@]}" stats

if [ "$keep_running" = 1 ]; then
  echo "== motionq-server keeps running on $listen (log: motionq-server.log); Ctrl-C stops it"
  trap 'rm -f "$labels"' EXIT
  trap 'kill -TERM "$server_pid" 2>/dev/null || true' INT TERM
  wait "$server_pid" || true               # interrupted by the signal ...
  wait "$server_pid" 2>/dev/null || true   # ... then until the server has finished shutting down
else
  echo "== stopping motionq-server"
fi
