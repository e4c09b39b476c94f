// MetricsEndpoint: serves GET /metrics over HTTP (cpp-httplib) for Prometheus to scrape; any
// other path is 404. The page is rendered afresh for each scrape by the caller's function; each
// rendering logs one line at debug level.
//
// Security follows the gRPC port's rules (server/tls.h, server/auth.h): a non-loopback address
// needs TLS and tokens, or --insecure; with TLS files the endpoint speaks HTTPS with the same
// certificate and key (and, with a client CA, requires client certificates); with a token
// table a scrape must send "Authorization: Bearer TOKEN" with a known token of either role
// (401 otherwise). Prometheus does all three (tls_config, authorization in its scrape config).
//
// Errors from Start: INVALID_ARGUMENT for a malformed address, FAILED_PRECONDITION from the
// exposure rule or for TLS files the HTTPS server cannot load, UNAVAILABLE when the port cannot
// be bound. Thread safety: the render function is called from the endpoint's own threads (at
// most two at once) and must be thread-safe; destruction stops the endpoint and waits for it.
#ifndef MOTIONQ_SERVER_METRICS_METRICS_ENDPOINT_H_
#define MOTIONQ_SERVER_METRICS_METRICS_ENDPOINT_H_

#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "server/auth.h"
#include "server/tls.h"

namespace httplib {
class Server;
}  // namespace httplib

namespace motionq::server::metrics {

struct EndpointOptions {
  std::string listen;                  // HOST:PORT; port 0 lets the OS choose
  TlsFiles tls;                        // HTTPS when enabled
  const TokenTable* tokens = nullptr;  // null: no authentication; must outlive the endpoint
  bool insecure = false;               // --insecure
};

class MetricsEndpoint {
 public:
  static absl::StatusOr<std::unique_ptr<MetricsEndpoint>> Start(
      const EndpointOptions& options, std::function<std::string()> render);
  ~MetricsEndpoint();
  MetricsEndpoint(const MetricsEndpoint&) = delete;
  MetricsEndpoint& operator=(const MetricsEndpoint&) = delete;

  // The port actually bound.
  int port() const { return port_; }
  // "http://HOST:PORT/metrics" (https with TLS), for logs and tests.
  const std::string& url() const { return url_; }

 private:
  MetricsEndpoint() = default;

  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
  int port_ = 0;
  std::string url_;
};

}  // namespace motionq::server::metrics

#endif  // MOTIONQ_SERVER_METRICS_METRICS_ENDPOINT_H_
