#include "server/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>
#include <spdlog/spdlog.h>

#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "server/server_metrics.h"
#include "util/status.h"

namespace motionq::server {
namespace {

// Upload chunks and inline ASF text travel in single messages; 16 MiB leaves room for both.
constexpr int kMaxMessageBytes = 16 << 20;

std::string HostOf(const std::string& listen) {
  const auto colon = listen.rfind(':');
  return colon == std::string::npos ? listen : listen.substr(0, colon);
}

}  // namespace

absl::StatusOr<std::unique_ptr<MotionqServer>> MotionqServer::Start(const ServerOptions& options) {
  std::unique_ptr<MotionqServer> server(new MotionqServer());
  MOTIONQ_ASSIGN_OR_RETURN(server->security_,
                           ServerSecurity::Create(options.listen, options.security));
  if (options.max_concurrent_uploads < 1) {
    return absl::InvalidArgumentError("max_concurrent_uploads must be at least 1");
  }
  MOTIONQ_ASSIGN_OR_RETURN(server->engine_, engine::MotionEngine::Open(options.engine));
  server->ingest_ = std::make_unique<IngestServiceImpl>(server->engine_.get());
  server->query_ = std::make_unique<QueryServiceImpl>(server->engine_.get());
  server->admin_ = std::make_unique<AdminServiceImpl>(server->engine_.get());
  server->uploads_ = std::make_unique<UploadAdmission>(options.max_concurrent_uploads);
  server->services_ = std::make_unique<GuardedServices>(
      server->ingest_.get(), server->query_.get(), server->admin_.get(),
      CallGuards{server->security_->tokens(), server->uploads_.get(),
                 options.upload_admission_wait});

  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  if (!options.metrics_listen.empty()) {
    server->rpc_metrics_ = std::make_unique<metrics::RpcMetrics>(metrics::MethodsOfServices(
        {"motionq.v1.IngestService", "motionq.v1.QueryService", "motionq.v1.AdminService",
         "grpc.reflection.v1alpha.ServerReflection"}));
    interceptors.push_back(
        std::make_unique<metrics::RpcMetricsInterceptorFactory>(server->rpc_metrics_.get()));
    // Before the gRPC port, so that a refused metrics address leaves nothing listening.
    MOTIONQ_ASSIGN_OR_RETURN(
        server->metrics_endpoint_,
        metrics::MetricsEndpoint::Start({options.metrics_listen, options.security.tls,
                                         server->security_->tokens(), options.security.insecure},
                                        [s = server.get()] {
                                          return RenderServerMetrics(*s->rpc_metrics_, *s->engine_,
                                                                     *s->uploads_);
                                        }));
  }
  interceptors.push_back(std::make_unique<RpcLogInterceptorFactory>());

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, server->security_->credentials(), &server->port_);
  server->services_->RegisterWith(builder);
  builder.SetMaxReceiveMessageSize(kMaxMessageBytes);
  // gRPC's sync server ends a thread that finds more than MAX_POLLERS others idle (default 2)
  // and starts new ones when calls overlap; on this kind of VM thread start-up (stack faults,
  // TLB shootdowns on exit) then costs more than a search. Idle threads are cheap: keep some.
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MIN_POLLERS, 2);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MAX_POLLERS, 16);
  builder.experimental().SetInterceptorCreators(std::move(interceptors));

  server->server_ = builder.BuildAndStart();
  if (!server->server_ || server->port_ == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on ", options.listen));
  }
  server->host_ = HostOf(options.listen);
  if (grpc::HealthCheckServiceInterface* health = server->server_->GetHealthCheckService()) {
    for (const char* service :
         {"motionq.v1.IngestService", "motionq.v1.QueryService", "motionq.v1.AdminService"}) {
      health->SetServingStatus(service, true);
    }
  }
  spdlog::info("listening on {}", server->address());
  if (server->metrics_endpoint_) {
    spdlog::info("metrics on {}", server->metrics_endpoint_->url());
    const bool tls = options.security.tls.enabled();
    const bool tokens = server->security_->tokens() != nullptr;
    if (!IsLoopbackAddress(options.metrics_listen) && !(tls && tokens)) {
      spdlog::warn("--insecure: serving metrics on {} without {}", options.metrics_listen,
                   !tls && !tokens ? "TLS and tokens" : (!tls ? "TLS" : "tokens"));
    }
  }
  spdlog::info("security: {}; at most {} uploads at once", server->security_->description(),
               options.max_concurrent_uploads);
  for (const std::string& warning : server->security_->warnings()) spdlog::warn("{}", warning);
  return server;
}

MotionqServer::~MotionqServer() {
  if (server_) {
    Shutdown(std::chrono::milliseconds(0));
    server_->Wait();
  }
}

std::string MotionqServer::address() const { return absl::StrCat(host_, ":", port_); }

void MotionqServer::Shutdown(std::chrono::milliseconds grace) {
  std::call_once(shutdown_once_, [&] {
    if (grpc::HealthCheckServiceInterface* health = server_->GetHealthCheckService()) {
      health->SetServingStatus(false);
    }
    server_->Shutdown(std::chrono::system_clock::now() + grace);
  });
}

void MotionqServer::Wait() { server_->Wait(); }

}  // namespace motionq::server
