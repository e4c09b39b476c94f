#include "server/rpc_log.h"

#include <absl/status/status.h>
#include <grpcpp/server_context.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <string>
#include <string_view>

#include "server/logging.h"

namespace motionq::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

// gRPC's codes are abseil's, number for number.
std::string StatusCodeName(grpc::StatusCode code) {
  return absl::StatusCodeToString(static_cast<absl::StatusCode>(code));
}

class RpcLogInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit RpcLogInterceptor(grpc::experimental::ServerRpcInfo* info)
      : method_(info->method() ? info->method() : "?"),
        context_(info->server_context()),
        start_(std::chrono::steady_clock::now()) {}

  ~RpcLogInterceptor() override {
    // A call torn down before the handler produced a status (client gone, server shutdown).
    if (!logged_) Log("ABANDONED", spdlog::level::warn);
  }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    // The call's peer is known from its first batch on, not yet when the interceptor is made.
    if (peer_.empty()) peer_ = context_->peer();
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::StatusCode code = methods->GetSendStatus().error_code();
      Log(StatusCodeName(code), LevelFor(code));
    }
    methods->Proceed();
  }

 private:
  static spdlog::level::level_enum LevelFor(grpc::StatusCode code) {
    switch (code) {
      case grpc::StatusCode::OK:
      case grpc::StatusCode::INVALID_ARGUMENT:
      case grpc::StatusCode::NOT_FOUND:
      case grpc::StatusCode::FAILED_PRECONDITION:
      case grpc::StatusCode::RESOURCE_EXHAUSTED:
      case grpc::StatusCode::CANCELLED:
      case grpc::StatusCode::DEADLINE_EXCEEDED:
        return spdlog::level::info;  // the caller's doing, not the server's
      default:
        return spdlog::level::err;
    }
  }

  void Log(std::string_view code, spdlog::level::level_enum level) {
    logged_ = true;
    if (!spdlog::should_log(level)) return;
    const auto micros = std::chrono::duration_cast<std::chrono::microseconds>(
                            std::chrono::steady_clock::now() - start_)
                            .count();
    LogRpc(level, {method_, absl::string_view(code.data(), code.size()), micros, peer_});
  }

  std::string method_;
  grpc::ServerContextBase* context_;
  std::string peer_;
  std::chrono::steady_clock::time_point start_;
  bool logged_ = false;
};

}  // namespace

grpc::experimental::Interceptor* RpcLogInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  return new RpcLogInterceptor(info);
}

}  // namespace motionq::server
