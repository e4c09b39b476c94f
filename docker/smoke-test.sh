#!/usr/bin/env bash
# Container smoke test, for a machine with podman and buildah but no Docker engine (see
# docker/README.md). Run as root from anywhere:  bash docker/smoke-test.sh
#
# 1. installs podman, buildah, runc and debootstrap if missing and sets up containers.conf;
# 2. makes the local Debian 12 base image with debootstrap if it is missing;
# 3. builds docker/Dockerfile with buildah; checks that the server refuses plain text on 0.0.0.0
#    unless MOTIONQ_INSECURE=on; starts the image with podman on a fresh named volume;
# 4. waits for grpc.health.v1 SERVING (host client and the image's own HEALTHCHECK), uploads
#    sample clips from tests/data with the host's client, searches; reads /metrics (the upload
#    and search counts must be there), checks that every log line is a JSON object
#    (MOTIONQ_LOG_FORMAT=json), exports a clip (byte-identical) and takes a backup;
# 5. stops the container (SIGTERM: must exit 0), starts a new one on the same volume, checks that
#    the clips survived and that the search answers the same;
# 6. removes the containers, the volume and the image it made (the base image is kept for the
#    next run unless MOTIONQ_SMOKE_REMOVE_BASE=1).
#
# Environment: MOTIONQ_BUILD_DIR (host build folder for the client, default build),
# MOTIONQ_CLIENT (a prebuilt client binary instead), MOTIONQ_BUILD_JOBS (default nproc),
# MOTIONQ_BASE_IMAGE (default localhost/bookworm-base:latest, made here when missing).
set -euo pipefail
cd "$(dirname "$0")/.."

readonly default_base=localhost/bookworm-base:latest
readonly base_image=${MOTIONQ_BASE_IMAGE:-$default_base}
readonly build_dir=${MOTIONQ_BUILD_DIR:-build}
readonly jobs=${MOTIONQ_BUILD_JOBS:-$(nproc)}
readonly image=localhost/motionq:smoke-$$
readonly volume=motionq-smoke-$$
readonly container=motionq-smoke-$$
readonly health_timeout=60

step() { printf '\n==> [%s, %ss] %s\n' "$(date -u +%H:%M:%S)" "$SECONDS" "$*"; }
fail() {
  echo "smoke-test: FAIL: $*" >&2
  exit 1
}
# json TEXT EXPR: the Python expression EXPR over d, the parsed JSON TEXT (strings print bare).
json() {
  python3 -c 'import json, sys
d = json.loads(sys.argv[1])
r = eval(sys.argv[2])
print(r if isinstance(r, str) else json.dumps(r))' "$1" "$2"
}
# runc: crun is refused on these machines (docs in docker/README.md).
# Without systemd podman cannot schedule the image's HEALTHCHECK and says so on every run, start
# and rm; this script runs the health check itself, so those lines are dropped.
pm() { podman --runtime runc "$@" 2> >(grep -v 'unable to get systemd connection' >&2); }

cleanup() {
  local rc=$?
  set +e
  if [ "$rc" -ne 0 ] && pm container exists "$container" 2>/dev/null; then
    echo "---- last server log lines ----" >&2
    pm logs --tail 40 "$container" >&2
  fi
  step "cleanup: container, volume and image"
  pm rm -f -t 5 "$container" "$container-open" >/dev/null 2>&1
  pm volume rm -f "$volume" >/dev/null 2>&1
  pm rmi -f "$image" >/dev/null 2>&1
  if [ "${MOTIONQ_SMOKE_REMOVE_BASE:-0}" = 1 ]; then
    pm rmi -f "$base_image" >/dev/null 2>&1
  fi
  [ -n "${rootfs:-}" ] && rm -rf "$rootfs"
  if [ "$rc" -eq 0 ]; then
    echo "smoke-test: PASS in ${SECONDS}s"
  else
    echo "smoke-test: FAIL (exit $rc) after ${SECONDS}s" >&2
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

[ "$(id -u)" -eq 0 ] || fail "run as root (buildah chroot isolation and podman need it here)"

# --- 1. tools --------------------------------------------------------------------------------
step "tools: podman buildah runc debootstrap"
tools=(podman buildah runc debootstrap)
missing=()
for p in "${tools[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q "${missing[@]}"
fi
# Podman's default rlimits are refused in these sandboxes and there is no systemd for cgroups.
conf=$'[containers]\ndefault_ulimits = []\n[engine]\ncgroup_manager = "cgroupfs"'
if [ "$(cat /etc/containers/containers.conf 2>/dev/null)" != "$conf" ]; then
  echo "writing /etc/containers/containers.conf"
  mkdir -p /etc/containers
  printf '%s\n' "$conf" >/etc/containers/containers.conf
fi

# --- 2. base image ---------------------------------------------------------------------------
step "base image $base_image"
if pm image exists "$base_image"; then
  echo "present, reused"
elif [ "$base_image" = "$default_base" ]; then
  mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
  mirror=${mirror:-http://deb.debian.org/debian}
  rootfs=$(mktemp -d /tmp/motionq-rootfs.XXXXXX)
  echo "debootstrap --variant=minbase bookworm from $mirror"
  debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$rootfs.log" 2>&1 ||
    { tail -20 "$rootfs.log" >&2; fail "debootstrap failed (log above)"; }
  rm -f "$rootfs.log"
  # Like debian:bookworm-slim: no package cache or lists (every stage runs apt-get update).
  rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
  tar -C "$rootfs" -c . | pm import -q - "$base_image" >/dev/null
  rm -rf "$rootfs"
  rootfs=
else
  fail "base image $base_image not found (only $default_base is made here)"
fi
echo "base size $(($(pm image inspect --format '{{.Size}}' "$base_image") / 1000000)) MB"

# --- 3. host client, image -------------------------------------------------------------------
if [ -n "${MOTIONQ_CLIENT:-}" ]; then
  client=$MOTIONQ_CLIENT
else
  step "host client: $build_dir/bin/motionq"
  [ -f "$build_dir/CMakeCache.txt" ] || cmake -S . -B "$build_dir" -G Ninja
  cmake --build "$build_dir" -j"$jobs" --target motionq
  client=$build_dir/bin/motionq
fi
[ -x "$client" ] || fail "client $client is not an executable"

step "build $image (buildah, chroot isolation, host network)"
# Docker format: the OCI format has no HEALTHCHECK.
buildah build --isolation=chroot --network=host --format docker \
  --build-arg BASE_IMAGE="$base_image" --build-arg BUILD_JOBS="$jobs" \
  -f docker/Dockerfile -t "$image" .
base_size=$(pm image inspect --format '{{.Size}}' "$base_image")
image_size=$(pm image inspect --format '{{.Size}}' "$image")
echo "image size $((image_size / 1000000)) MB, $(((image_size - base_size) / 1000000)) MB above the base"

# --- 4. run, health, upload, search ----------------------------------------------------------
server=
metrics=
start_container() {
  # Plain text on 0.0.0.0 inside is allowed explicitly: the ports are published on loopback only.
  pm run -d --name "$container" -p 127.0.0.1::50051 -p 127.0.0.1::9464 -v "$volume:/data" \
    -e MOTIONQ_INSECURE=on -e MOTIONQ_METRICS_LISTEN=0.0.0.0:9464 -e MOTIONQ_LOG_FORMAT=json \
    "$image" >/dev/null
  server=$(pm port "$container" 50051/tcp)
  server=${server/0.0.0.0/127.0.0.1}
  metrics=$(pm port "$container" 9464/tcp)
  metrics=http://${metrics/0.0.0.0/127.0.0.1}/metrics
  echo "container $container publishes 50051 on $server, metrics on $metrics"
}
# metric NAME{LABELS}: its value on the container's /metrics page (empty when absent).
metric() {
  python3 -c 'import sys, urllib.request
page = urllib.request.urlopen(sys.argv[1], timeout=5).read().decode()
for line in page.splitlines():
    if line.rsplit(" ", 1)[0] == sys.argv[2]:
        print(line.rsplit(" ", 1)[1])' "$metrics" "$1"
}

wait_serving() {
  local deadline=$((SECONDS + health_timeout)) out
  until out=$("$client" --server "$server" health 2>&1); do
    [ "$(pm inspect --format '{{.State.Running}}' "$container")" = true ] ||
      fail "container exited before SERVING"
    [ "$SECONDS" -lt "$deadline" ] || fail "not SERVING after ${health_timeout}s: $out"
    sleep 1
  done
  echo "health from the host: $out"
}

step "without MOTIONQ_INSECURE the server refuses plain text on 0.0.0.0"
if out=$(timeout 60 podman --runtime runc run --rm --name "$container-open" "$image" 2>&1); then
  fail "the server started on 0.0.0.0 without TLS, tokens or MOTIONQ_INSECURE: $out"
fi
grep -q -- "--insecure" <<<"$out" || fail "refused without naming --insecure: $out"
echo "refused: $(grep -- "--insecure" <<<"$out" | head -1)"

step "start on the new volume $volume"
pm volume create "$volume" >/dev/null
start_container
wait_serving
uid=$(pm exec "$container" id -u)
[ "$uid" != 0 ] || fail "the server runs as root"
echo "server runs as uid $uid"
step "image HEALTHCHECK (podman healthcheck run)"
pm healthcheck run "$container" || fail "the image's HEALTHCHECK reports unhealthy"
echo "healthy"

step "upload sample clips from the host"
# name:asf:amc:label, from tests/data (LF and CRLF files, four skeletons).
clips=(07_01:07.asf:07_01.amc:walk 09_01:09.asf:09_01.amc:run 16_35:16.asf:16_35.amc:run
  131_07:131.asf:131_07.amc:jump)
ids=()
for clip in "${clips[@]}"; do
  IFS=: read -r name asf amc label <<<"$clip"
  out=$("$client" --server "$server" --json upload --asf "tests/data/$asf" \
    --amc "tests/data/$amc" --name "$name" --label "$label") || fail "upload of $amc failed"
  id=$(json "$out" 'd["id"]')
  echo "uploaded $amc as clip $id: $(json "$out" '"%d frames, %d windows, histogram %s" % (
    d["frames"], d["windows"], json.dumps(d["histogram"]))')"
  ids+=("$id")
done
[ "$(printf '%s\n' "${ids[@]}" | sort -u | wc -l)" -eq ${#clips[@]} ] ||
  fail "uploads did not get distinct ids: ${ids[*]}"

search() {
  local out
  out=$("$client" --server "$server" --json search --id "${ids[0]}" -k 5) ||
    fail "search --id ${ids[0]} failed"
  json "$out" '[[h["id"], h["name"], h["distance"]] for h in d["hits"]]'
}
step "search --id ${ids[0]}"
hits_before=$(search)
echo "hits (id, name, distance): $hits_before"
# Every other stored clip, not the query itself (the order is the algorithm's business).
others=$(IFS=,; echo "${ids[*]:1}")
[ "$(json "$hits_before" "sorted(h[0] for h in d) == sorted([$others])")" = true ] ||
  fail "expected the hits to be clips $others, got $hits_before"
[ "$(json "$hits_before" 'all(a[2] <= b[2] for a, b in zip(d, d[1:]))')" = true ] ||
  fail "hits are not in increasing distance: $hits_before"
echo "server log, last lines:"
pm logs --tail 3 "$container" 2>&1 | sed 's/^/  /'

step "metrics, JSON logs, export, backup"
uploads=$(metric 'grpc_server_handled_total{grpc_method="UploadClip",grpc_service="motionq.v1.IngestService",grpc_type="client_stream",grpc_code="OK"}')
[ "$uploads" = "${#clips[@]}" ] || fail "/metrics counts ${uploads:-no} uploads, expected ${#clips[@]}"
searches=$(metric 'grpc_server_handled_total{grpc_method="SearchById",grpc_service="motionq.v1.QueryService",grpc_type="unary",grpc_code="OK"}')
[ "$searches" = 1 ] || fail "/metrics counts ${searches:-no} searches, expected 1"
echo "/metrics: $uploads uploads, $searches search, $(metric motionq_clips_indexed) clips indexed"
pm logs "$container" 2>&1 | python3 -c 'import json, sys
lines = [line for line in sys.stdin if line.strip()]
rpcs = [json.loads(line) for line in lines]
assert all(isinstance(r, dict) and "time" in r and "level" in r for r in rpcs), "not JSON lines"
rpcs = [r for r in rpcs if r.get("message") == "rpc"]
assert rpcs and all({"method", "code", "duration_us", "peer"} <= r.keys() for r in rpcs), rpcs
print("log: %d JSON lines, %d of them RPCs" % (len(lines), len(rpcs)))' ||
  fail "the server's log is not one JSON object per line"
scratch=$(mktemp -d /tmp/motionq-smoke-XXXXXX)
"$client" --server "$server" export "${ids[0]}" --out "$scratch/clip.amc" >/dev/null ||
  fail "export of clip ${ids[0]} failed"
cmp -s "$scratch/clip.amc" tests/data/07_01.amc || fail "the exported clip differs from the upload"
echo "export: clip ${ids[0]} is byte-identical to tests/data/07_01.amc"
"$client" --server "$server" backup --out "$scratch/backup.db" | head -1 || fail "backup failed"
[ "$(head -c 15 "$scratch/backup.db")" = "SQLite format 3" ] || fail "the backup is not a SQLite file"
rm -rf "$scratch"

# --- 5. restart on the same volume -----------------------------------------------------------
step "stop (SIGTERM), remove the container, start a new one on the same volume"
pm stop -t 30 "$container" >/dev/null
exit_code=$(pm inspect --format '{{.State.ExitCode}}' "$container")
[ "$exit_code" = 0 ] || fail "the server exited with $exit_code on SIGTERM (expected 0)"
echo "server exited 0 on SIGTERM"
pm rm "$container" >/dev/null
mountpoint=$(pm volume inspect --format '{{.Mountpoint}}' "$volume")
echo "volume $volume holds: $(ls "$mountpoint" | tr '\n' ' ')"
[ -s "$mountpoint/motionq.db" ] || fail "no motionq.db in the volume"
start_container
wait_serving

step "the clips survived"
for i in "${!ids[@]}"; do
  IFS=: read -r name _ _ _ <<<"${clips[$i]}"
  out=$("$client" --server "$server" --json get "${ids[$i]}") || fail "get ${ids[$i]} failed"
  [ "$(json "$out" 'd["name"]')" = "$name" ] || fail "clip ${ids[$i]} is not $name: $out"
  echo "clip ${ids[$i]} ($name) still stored"
done
hits_after=$(search)
[ "$hits_after" = "$hits_before" ] ||
  fail "search answers differently after the restart: $hits_after (before: $hits_before)"
echo "search --id ${ids[0]} answers the same: $hits_after"
