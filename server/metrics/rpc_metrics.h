// RpcMetrics: per-method counters and latency histograms of every RPC the server handles,
// named and labelled as the gRPC ecosystem's Prometheus metrics (go-grpc-prometheus,
// grpc-ecosystem/go-grpc-middleware) so that existing dashboards and alerts work unchanged:
//
//   grpc_server_started_total{grpc_type,grpc_service,grpc_method}             counter
//   grpc_server_handled_total{grpc_type,grpc_service,grpc_method,grpc_code}   counter
//   grpc_server_msg_received_total{grpc_type,grpc_service,grpc_method}        counter
//   grpc_server_msg_sent_total{grpc_type,grpc_service,grpc_method}            counter
//   grpc_server_handling_seconds{grpc_type,grpc_service,grpc_method}          histogram
//   motionq_rpcs_in_flight{grpc_type,grpc_service,grpc_method}                gauge
//
// grpc_type is unary, client_stream, server_stream or bidi_stream; grpc_code is the status
// code as Go names it (OK, Canceled, InvalidArgument, NotFound, ...). A call torn down before
// it sent a status (client gone, server shut down) counts as Canceled. The methods named at
// construction appear with zero counts from the first scrape, as go-grpc-prometheus's
// InitializeMetrics does, so rate() and increase() work from the first call on; any other
// method is added when first seen.
//
// Cost: the interceptor (RpcMetricsInterceptorFactory) does one hash lookup, two clock reads
// and a handful of relaxed atomic increments per call; measured by bench/server_benchmark.cc.
//
// Thread safety: every method may be called from any thread. The interceptor factory borrows
// the RpcMetrics, which must outlive the server.
#ifndef MOTIONQ_SERVER_METRICS_RPC_METRICS_H_
#define MOTIONQ_SERVER_METRICS_RPC_METRICS_H_

#include <grpcpp/support/server_interceptor.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "server/metrics/prometheus_text.h"

namespace motionq::server::metrics {

enum class RpcType { kUnary, kClientStream, kServerStream, kBidiStream };

struct RpcMethod {
  std::string service;  // "motionq.v1.QueryService"
  std::string method;   // "SearchById"
  RpcType type = RpcType::kUnary;
};

// Every method of the named services in the generated protobuf descriptor pool, plus the
// standard health service's (grpc.health.v1.Health, which gRPC serves without a descriptor).
std::vector<RpcMethod> MethodsOfServices(const std::vector<std::string>& service_names);

// Upper bounds of the grpc_server_handling_seconds buckets: 100 us to 5 min, so that both a
// search (tens of microseconds) and a backup (minutes) land in a bucket of their own size.
inline constexpr std::array<double, 19> kHandlingSecondsBounds = {
    0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
    0.25,   0.5,     1,      2.5,   5,      10,    30,   60,    300};

// gRPC status codes 0..16.
inline constexpr int kStatusCodeCount = 17;

class RpcMetrics {
 public:
  explicit RpcMetrics(const std::vector<RpcMethod>& methods);
  RpcMetrics(const RpcMetrics&) = delete;
  RpcMetrics& operator=(const RpcMetrics&) = delete;

  // One method's counters; stable for the life of the RpcMetrics.
  struct alignas(64) Counters {
    RpcMethod name;
    std::atomic<std::uint64_t> started{0};
    std::atomic<std::uint64_t> received{0};
    std::atomic<std::uint64_t> sent{0};
    std::atomic<std::int64_t> in_flight{0};
    std::array<std::atomic<std::uint64_t>, kStatusCodeCount> handled{};
    // Calls per bucket (not cumulative); the last one is +Inf.
    std::array<std::atomic<std::uint64_t>, kHandlingSecondsBounds.size() + 1> buckets{};
    std::atomic<std::uint64_t> nanoseconds{0};
  };

  // The counters of `path` ("/package.Service/Method"), created when first seen.
  Counters& For(absl::string_view path, RpcType type);

  // Records the start of a call, and its end with its status code and duration.
  static void Started(Counters& counters);
  static void Handled(Counters& counters, int code, std::int64_t nanoseconds);

  // Appends every family above to `page`.
  void Render(PrometheusText& page) const;

 private:
  using Table = absl::flat_hash_map<std::string, std::unique_ptr<Counters>>;

  const Table known_;  // read without a lock: never changes after construction
  mutable absl::Mutex mutex_;
  Table others_ ABSL_GUARDED_BY(mutex_);
};

// Counts every call of the server it is installed in (ServerBuilder's interceptor creators).
class RpcMetricsInterceptorFactory : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit RpcMetricsInterceptorFactory(RpcMetrics* metrics) : metrics_(*metrics) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;

 private:
  RpcMetrics& metrics_;
};

}  // namespace motionq::server::metrics

#endif  // MOTIONQ_SERVER_METRICS_RPC_METRICS_H_
