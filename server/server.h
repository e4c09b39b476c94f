// MotionqServer: the motionq gRPC server, with the ingest, query and admin services, standard
// health checking (grpc.health.v1) and server reflection, one log line per RPC and, when asked
// for, a Prometheus /metrics endpoint (server/server_metrics.h).
//
// Start checks the security options (server/security.h: TLS files, tokens file, the rule that a
// non-loopback address needs TLS and tokens or --insecure) and opens the database (installing
// the default codebook on an empty one) before it binds the port, so a server that is listening
// is ready to answer. Shutdown stops accepting calls,
// lets in-flight ones finish until the grace period ends (then cancels them) and reports
// NOT_SERVING on the health service; the database is closed when the server is destroyed.
//
// Thread safety: Shutdown may be called from any thread (once or more); Wait blocks until the
// server has shut down.
#ifndef MOTIONQ_SERVER_SERVER_H_
#define MOTIONQ_SERVER_SERVER_H_

#include <grpcpp/server.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/statusor.h"
#include "engine/motion_engine.h"
#include "server/admin_service.h"
#include "server/guarded_services.h"
#include "server/ingest_service.h"
#include "server/metrics/metrics_endpoint.h"
#include "server/metrics/rpc_metrics.h"
#include "server/query_service.h"
#include "server/rpc_log.h"
#include "server/security.h"
#include "server/upload_admission.h"

namespace motionq::server {

struct ServerOptions {
  // host:port; port 0 lets the OS choose (see MotionqServer::port).
  std::string listen = "127.0.0.1:50051";
  // host:port of the Prometheus /metrics endpoint (server/server_metrics.h); empty: none, and
  // no per-call metrics work either. Under the same exposure rule and TLS as `listen`.
  std::string metrics_listen;
  engine::EngineOptions engine;
  // TLS, tokens and --insecure (server/security.h).
  SecurityOptions security;
  // Clip streams (UploadClip, SearchByExample) handled at once; more get RESOURCE_EXHAUSTED.
  int max_concurrent_uploads = kDefaultMaxConcurrentUploads;
  // How long an excess clip stream waits for a place before RESOURCE_EXHAUSTED.
  std::chrono::milliseconds upload_admission_wait = kDefaultUploadAdmissionWait;
};

class MotionqServer {
 public:
  static absl::StatusOr<std::unique_ptr<MotionqServer>> Start(const ServerOptions& options);
  ~MotionqServer();

  // The port actually bound.
  int port() const { return port_; }
  // host:port with the bound port, for clients.
  std::string address() const;

  void Shutdown(std::chrono::milliseconds grace);
  void Wait();

  engine::MotionEngine& engine() { return *engine_; }
  // The /metrics URL, or empty when metrics are off.
  std::string metrics_url() const { return metrics_endpoint_ ? metrics_endpoint_->url() : ""; }

 private:
  MotionqServer() = default;

  std::string host_;
  int port_ = 0;
  std::unique_ptr<engine::MotionEngine> engine_;
  std::unique_ptr<IngestServiceImpl> ingest_;
  std::unique_ptr<QueryServiceImpl> query_;
  std::unique_ptr<AdminServiceImpl> admin_;
  std::unique_ptr<ServerSecurity> security_;
  std::unique_ptr<UploadAdmission> uploads_;
  std::unique_ptr<GuardedServices> services_;  // token and admission checks before the services
  std::unique_ptr<metrics::RpcMetrics> rpc_metrics_;  // null when metrics are off
  std::unique_ptr<metrics::MetricsEndpoint> metrics_endpoint_;
  std::unique_ptr<grpc::Server> server_;
  std::once_flag shutdown_once_;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_SERVER_H_
