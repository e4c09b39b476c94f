# A Prometheus scrape configuration for motionq-server's /metrics endpoint
# (motionq-server --metrics-listen HOST:PORT, or MOTIONQ_METRICS_LISTEN in the container).
# docker/compose.yaml mounts it into its prometheus service (--profile monitoring); elsewhere:
#   prometheus --config.file=docker/prometheus.yml
global:
  scrape_interval: 15s
  scrape_timeout: 10s

scrape_configs:
  - job_name: motionq
    static_configs:
      # The compose service's name; use HOST:9464 for a server elsewhere.
      - targets: ['motionq:9464']
    # A server with TLS serves https with its own certificate, and a server with a tokens file
    # wants a bearer token (either role):
    # scheme: https
    # tls_config:
    #   ca_file: /etc/prometheus/motionq-ca.pem
    # authorization:
    #   credentials_file: /etc/prometheus/motionq-token

# Useful queries:
#   sum by (grpc_method, grpc_code) (rate(grpc_server_handled_total{job="motionq"}[5m]))
#   histogram_quantile(0.99, sum by (le, grpc_method)
#     (rate(grpc_server_handling_seconds_bucket{job="motionq"}[5m])))
#   sum by (grpc_method) (motionq_rpcs_in_flight)
#   rate(motionq_upload_bytes_total[5m]), motionq_clips_indexed, motionq_database_size_bytes
#   process_resident_memory_bytes{job="motionq"}
