# motionq as a compose service:  docker compose -f docker/compose.yaml up -d --build
# With Prometheus beside it:       docker compose -f docker/compose.yaml --profile monitoring up -d
# The ports are published on loopback only; see docker/README.md before exposing them further.
name: motionq

services:
  motionq:
    image: motionq:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args:
        BASE_IMAGE: ${MOTIONQ_BASE_IMAGE:-debian:bookworm-slim}
    restart: unless-stopped
    environment:
      MOTIONQ_LISTEN: 0.0.0.0:50051
      MOTIONQ_DB: /data/motionq.db
      MOTIONQ_LOG_LEVEL: ${MOTIONQ_LOG_LEVEL:-info}
      # The server refuses a non-loopback bind without TLS and tokens unless told otherwise; inside
      # the container it must bind 0.0.0.0, and the port below is published on loopback only.
      # Publishing it further? Set MOTIONQ_TLS_CERT, MOTIONQ_TLS_KEY, MOTIONQ_TOKENS_FILE and "off".
      MOTIONQ_INSECURE: ${MOTIONQ_INSECURE:-on}
      # Prometheus metrics at http://HOST:9464/metrics; the same exposure rule as the gRPC port.
      MOTIONQ_METRICS_LISTEN: 0.0.0.0:9464
      MOTIONQ_LOG_FORMAT: ${MOTIONQ_LOG_FORMAT:-text}
    ports:
      - "${MOTIONQ_PUBLISH:-127.0.0.1:50051}:50051"
      - "${MOTIONQ_METRICS_PUBLISH:-127.0.0.1:9464}:9464"
    volumes:
      - motionq-data:/data
    healthcheck:
      test: ["CMD", "motionq", "health", "--server", "127.0.0.1:50051"]
      interval: 10s
      timeout: 5s
      start_period: 20s
      retries: 3
    # Leaves the server time to finish in-flight RPCs and close the database on SIGTERM.
    stop_grace_period: 30s

  # Scrapes motionq every 15 s with docker/prometheus.yml; only with --profile monitoring.
  prometheus:
    image: prom/prometheus:v2.42.0
    profiles: [monitoring]
    restart: unless-stopped
    command:
      - --config.file=/etc/prometheus/prometheus.yml
      - --storage.tsdb.path=/prometheus
    volumes:
      - ./prometheus.yml:/etc/prometheus/prometheus.yml:ro
      - prometheus-data:/prometheus
    ports:
      - "127.0.0.1:9090:9090"
    depends_on:
      - motionq

volumes:
  motionq-data:
  prometheus-data:
