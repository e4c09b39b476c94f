#include "server/metrics/metrics_endpoint.h"

#include <httplib.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "server/metrics/prometheus_text.h"
#include "util/status.h"

namespace motionq::server::metrics {
namespace {

struct HostPort {
  std::string host;  // without brackets
  int port = 0;
};

absl::StatusOr<HostPort> ParseListen(const std::string& listen) {
  const auto colon = listen.rfind(':');
  int port = -1;
  if (colon == std::string::npos || colon == 0 ||
      !absl::SimpleAtoi(absl::string_view(listen).substr(colon + 1), &port) || port < 0 ||
      port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat("metrics address \"", listen, "\": expected HOST:PORT, e.g. 127.0.0.1:9464"));
  }
  std::string host = listen.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  return HostPort{host, port};
}

// The token of "Authorization: Bearer TOKEN", or empty.
std::string BearerToken(const httplib::Request& request) {
  std::string value = request.get_header_value("Authorization");
  constexpr absl::string_view kScheme = "Bearer ";
  if (value.size() <= kScheme.size() ||
      !absl::EqualsIgnoreCase(absl::string_view(value).substr(0, kScheme.size()), kScheme)) {
    return "";
  }
  return value.substr(kScheme.size());
}

}  // namespace

absl::StatusOr<std::unique_ptr<MetricsEndpoint>> MetricsEndpoint::Start(
    const EndpointOptions& options, std::function<std::string()> render) {
  MOTIONQ_ASSIGN_OR_RETURN(const HostPort address, ParseListen(options.listen));
  absl::Status policy = CheckTransportPolicy(options.listen, options.tls.enabled(),
                                             options.tokens != nullptr, options.insecure);
  if (!policy.ok()) {
    return absl::FailedPreconditionError(absl::StrCat("--metrics-listen: ", policy.message()));
  }
  std::unique_ptr<MetricsEndpoint> endpoint(new MetricsEndpoint());
  if (options.tls.enabled()) {
    const std::string& ca = options.tls.client_ca_path;
    auto https = std::make_unique<httplib::SSLServer>(options.tls.cert_path.c_str(),
                                                      options.tls.key_path.c_str(),
                                                      ca.empty() ? nullptr : ca.c_str());
    if (!https->is_valid()) {
      return absl::FailedPreconditionError(absl::StrCat(
          "--metrics-listen: cannot serve HTTPS with ", options.tls.cert_path, " and ",
          options.tls.key_path, ca.empty() ? "" : absl::StrCat(" (client CA ", ca, ")")));
    }
    endpoint->http_ = std::move(https);
  } else {
    endpoint->http_ = std::make_unique<httplib::Server>();
  }
  httplib::Server& http = *endpoint->http_;
  // Scrapes are rare and small: two threads serve them, however many cores the host has.
  http.new_task_queue = [] { return new httplib::ThreadPool(2); };
  http.set_read_timeout(std::chrono::seconds(10));
  http.set_write_timeout(std::chrono::seconds(10));
  http.set_payload_max_length(64 * 1024);
  // SO_REUSEADDR only: cpp-httplib's default adds SO_REUSEPORT, which would let a second
  // process bind the same port and silently take half the scrapes.
  http.set_socket_options([](socket_t socket) {
    int on = 1;
    ::setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));
  });
  const TokenTable* tokens = options.tokens;
  http.Get("/metrics", [tokens, render = std::move(render)](const httplib::Request& request,
                                                            httplib::Response& response) {
    if (tokens != nullptr && !tokens->RoleOf(BearerToken(request)).has_value()) {
      response.status = 401;
      response.set_header("WWW-Authenticate", "Bearer");
      response.set_content("a known bearer token is required\n", "text/plain");
      return;
    }
    response.set_content(render(), kPrometheusTextContentType);
    spdlog::debug("metrics page rendered for {}", request.remote_addr);
  });

  if (address.port == 0) {
    endpoint->port_ = http.bind_to_any_port(address.host);
  } else if (http.bind_to_port(address.host, address.port)) {
    endpoint->port_ = address.port;
  }
  if (endpoint->port_ <= 0) {
    return absl::UnavailableError(
        absl::StrCat("--metrics-listen: cannot listen on ", options.listen));
  }
  auto stopped = std::make_shared<std::atomic<bool>>(false);
  endpoint->thread_ = std::thread([&http, stopped] {
    http.listen_after_bind();
    *stopped = true;
  });
  // stop() is lost on a server not yet running; the destructor relies on this wait.
  while (!http.is_running() && !*stopped) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!http.is_running()) {
    return absl::UnavailableError(
        absl::StrCat("--metrics-listen: cannot serve on ", options.listen));
  }
  const std::string host = address.host.find(':') != std::string::npos
                               ? absl::StrCat("[", address.host, "]")
                               : address.host;
  endpoint->url_ = absl::StrCat(options.tls.enabled() ? "https://" : "http://", host, ":",
                                endpoint->port_, "/metrics");
  return endpoint;
}

MetricsEndpoint::~MetricsEndpoint() {
  if (http_ == nullptr) return;
  http_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace motionq::server::metrics
