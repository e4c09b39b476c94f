# motionq as a compose service:  docker compose -f docker/compose.yaml up -d --build
# The port is published on loopback only; see docker/README.md before exposing it further.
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
    ports:
      - "${MOTIONQ_PUBLISH:-127.0.0.1:50051}:50051"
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

volumes:
  motionq-data:
