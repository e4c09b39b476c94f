// One log line per RPC (server/logging.h): method, final status code, latency and the peer's
// address.
//
// Installed as a gRPC server interceptor so that every service (including health and
// reflection) is covered in one place. Only the method path, the status code, the latency and
// the peer address are logged, never request content or status messages: messages can quote clip
// names, and clip metadata (names, labels, subjects, tags) may identify patients.
//
// Thread safety: the factory is shared by all server threads; each interceptor belongs to one
// RPC.
#ifndef MOTIONQ_SERVER_RPC_LOG_H_
#define MOTIONQ_SERVER_RPC_LOG_H_

#include <grpcpp/support/server_interceptor.h>

#include <memory>

namespace motionq::server {

class RpcLogInterceptorFactory : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_RPC_LOG_H_
