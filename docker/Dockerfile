# motionq container image: the gRPC server (motionq-server), the client CLI (motionq, also used by
# the health check) and the default codebook, on Debian 12.
#
# Build from the repository root (the build context must be the root, see /.dockerignore):
#   docker build -f docker/Dockerfile -t motionq .
# On machines without a registry, pass a local Debian 12 image (see docker/README.md):
#   buildah build --format docker --build-arg BASE_IMAGE=localhost/bookworm-base:latest ...
ARG BASE_IMAGE=debian:bookworm-slim

# --- build stage: compilers and -dev packages, discarded after the build ---------------------
FROM ${BASE_IMAGE} AS build
ARG BUILD_JOBS=2
ARG DEBIAN_FRONTEND=noninteractive

# The project's own dependency list, so that the image follows it when a package is added.
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN bash /src/scripts/install-deps.sh --build-only && rm -rf /var/lib/apt/lists/*

COPY . /src
WORKDIR /src
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DMOTIONQ_BUILD_TESTS=OFF -DMOTIONQ_BUILD_BENCHMARKS=OFF \
 && cmake --build /build -j"${BUILD_JOBS}" --target motionq-server motionq \
 && mkdir -p /out/bin \
 && cp /build/bin/motionq-server /build/bin/motionq /out/bin/ \
 && strip --strip-unneeded /out/bin/* \
 && bash docker/runtime-packages.sh /out/bin/* > /out/runtime-packages \
 && echo "runtime packages:" $(cat /out/runtime-packages)

# --- runtime stage: only the shared libraries the binaries load --------------------------------
FROM ${BASE_IMAGE}
ARG DEBIAN_FRONTEND=noninteractive
COPY --from=build /out/runtime-packages /tmp/runtime-packages
RUN apt-get update -q \
 && xargs -a /tmp/runtime-packages apt-get install -y -q --no-install-recommends \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages \
 && groupadd --gid 10001 motionq \
 && useradd --uid 10001 --gid motionq --home-dir /data --no-create-home \
      --shell /usr/sbin/nologin motionq \
 && mkdir -p /data \
 && chown motionq:motionq /data

COPY --from=build /out/bin/ /usr/local/bin/
COPY data/default_codebook.pb /usr/local/share/motionq/default_codebook.pb

# Configuration: every server flag has an environment variable; override with -e / environment:.
ENV MOTIONQ_LISTEN=0.0.0.0:50051 \
    MOTIONQ_DB=/data/motionq.db \
    MOTIONQ_LOG_LEVEL=info \
    MOTIONQ_CODEBOOK=/usr/local/share/motionq/default_codebook.pb

# The SQLite database (and its -wal/-shm files) lives here; mount a named volume to keep it.
VOLUME ["/data"]
WORKDIR /data
# gRPC; and Prometheus metrics when MOTIONQ_METRICS_LISTEN=0.0.0.0:9464 is set.
EXPOSE 50051 9464
USER motionq

# Asks the standard grpc.health.v1 service on the port the server listens on.
HEALTHCHECK --interval=10s --timeout=5s --start-period=20s --retries=3 \
  CMD motionq health --server "127.0.0.1:${MOTIONQ_LISTEN##*:}" || exit 1

# Exec form: the server is PID 1 and receives SIGTERM itself for its graceful shutdown.
ENTRYPOINT ["motionq-server"]
