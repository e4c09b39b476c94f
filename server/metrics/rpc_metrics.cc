#include "server/metrics/rpc_metrics.h"

#include <google/protobuf/descriptor.h>

#include <algorithm>
#include <chrono>
#include <tuple>
#include <utility>

namespace motionq::server::metrics {
namespace {

using grpc::experimental::InterceptionHookPoints;
using Clock = std::chrono::steady_clock;

// As Go's codes.Code.String() spells them: the grpc_code values dashboards filter on.
constexpr std::array<absl::string_view, kStatusCodeCount> kCodeNames = {
    "OK",       "Canceled",       "Unknown",          "InvalidArgument",   "DeadlineExceeded",
    "NotFound", "AlreadyExists",  "PermissionDenied", "ResourceExhausted", "FailedPrecondition",
    "Aborted",  "OutOfRange",     "Unimplemented",    "Internal",          "Unavailable",
    "DataLoss", "Unauthenticated"};

constexpr int kCanceled = 1;

absl::string_view TypeLabel(RpcType type) {
  switch (type) {
    case RpcType::kUnary:
      return "unary";
    case RpcType::kClientStream:
      return "client_stream";
    case RpcType::kServerStream:
      return "server_stream";
    case RpcType::kBidiStream:
      return "bidi_stream";
  }
  return "unary";
}

RpcType TypeOf(grpc::experimental::ServerRpcInfo::Type type) {
  using Type = grpc::experimental::ServerRpcInfo::Type;
  switch (type) {
    case Type::UNARY:
      return RpcType::kUnary;
    case Type::CLIENT_STREAMING:
      return RpcType::kClientStream;
    case Type::SERVER_STREAMING:
      return RpcType::kServerStream;
    case Type::BIDI_STREAMING:
      return RpcType::kBidiStream;
  }
  return RpcType::kUnary;
}

std::string PathOf(const RpcMethod& method) { return "/" + method.service + "/" + method.method; }

// "/package.Service/Method" split at its last slash; the whole path as the method otherwise.
RpcMethod MethodOfPath(absl::string_view path, RpcType type) {
  const auto slash = path.rfind('/');
  if (path.size() < 2 || path.front() != '/' || slash == 0 || slash == absl::string_view::npos) {
    return {"unknown", std::string(path), type};
  }
  return {std::string(path.substr(1, slash - 1)), std::string(path.substr(slash + 1)), type};
}

std::unique_ptr<RpcMetrics::Counters> NewCounters(RpcMethod name) {
  auto counters = std::make_unique<RpcMetrics::Counters>();
  counters->name = std::move(name);
  return counters;
}

class RpcMetricsInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit RpcMetricsInterceptor(RpcMetrics::Counters& counters)
      : counters_(counters), start_(Clock::now()) {
    RpcMetrics::Started(counters_);
  }

  ~RpcMetricsInterceptor() override {
    if (!handled_) Finish(kCanceled);
  }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    // The read that finds the end of a client stream comes here too, without a message.
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_MESSAGE) &&
        methods->GetRecvMessage() != nullptr) {
      counters_.received.fetch_add(1, std::memory_order_relaxed);
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_MESSAGE)) {
      counters_.sent.fetch_add(1, std::memory_order_relaxed);
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      Finish(static_cast<int>(methods->GetSendStatus().error_code()));
    }
    methods->Proceed();
  }

 private:
  void Finish(int code) {
    handled_ = true;
    RpcMetrics::Handled(
        counters_, code,
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start_).count());
  }

  RpcMetrics::Counters& counters_;
  const Clock::time_point start_;
  bool handled_ = false;
};

}  // namespace

std::vector<RpcMethod> MethodsOfServices(const std::vector<std::string>& service_names) {
  std::vector<RpcMethod> methods;
  for (const std::string& name : service_names) {
    const google::protobuf::ServiceDescriptor* service =
        google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(name);
    if (service == nullptr) continue;
    for (int i = 0; i < service->method_count(); ++i) {
      const google::protobuf::MethodDescriptor* method = service->method(i);
      RpcType type = RpcType::kUnary;
      if (method->client_streaming() && method->server_streaming()) {
        type = RpcType::kBidiStream;
      } else if (method->client_streaming()) {
        type = RpcType::kClientStream;
      } else if (method->server_streaming()) {
        type = RpcType::kServerStream;
      }
      methods.push_back({name, method->name(), type});
    }
  }
  methods.push_back({"grpc.health.v1.Health", "Check", RpcType::kUnary});
  methods.push_back({"grpc.health.v1.Health", "Watch", RpcType::kServerStream});
  return methods;
}

namespace {

absl::flat_hash_map<std::string, std::unique_ptr<RpcMetrics::Counters>> TableOf(
    const std::vector<RpcMethod>& methods) {
  absl::flat_hash_map<std::string, std::unique_ptr<RpcMetrics::Counters>> table;
  for (const RpcMethod& method : methods) table.emplace(PathOf(method), NewCounters(method));
  return table;
}

}  // namespace

RpcMetrics::RpcMetrics(const std::vector<RpcMethod>& methods) : known_(TableOf(methods)) {}

RpcMetrics::Counters& RpcMetrics::For(absl::string_view path, RpcType type) {
  if (const auto it = known_.find(path); it != known_.end()) return *it->second;
  absl::MutexLock lock(&mutex_);
  std::unique_ptr<Counters>& counters = others_[path];
  if (counters == nullptr) counters = NewCounters(MethodOfPath(path, type));
  return *counters;
}

void RpcMetrics::Started(Counters& counters) {
  counters.started.fetch_add(1, std::memory_order_relaxed);
  counters.in_flight.fetch_add(1, std::memory_order_relaxed);
}

void RpcMetrics::Handled(Counters& counters, int code, std::int64_t nanoseconds) {
  if (code < 0 || code >= kStatusCodeCount) code = 2;  // Unknown
  counters.handled[code].fetch_add(1, std::memory_order_relaxed);
  counters.in_flight.fetch_sub(1, std::memory_order_relaxed);
  const double seconds = static_cast<double>(nanoseconds) * 1e-9;
  const auto bucket = static_cast<std::size_t>(
      std::lower_bound(kHandlingSecondsBounds.begin(), kHandlingSecondsBounds.end(), seconds) -
      kHandlingSecondsBounds.begin());
  counters.buckets[bucket].fetch_add(1, std::memory_order_relaxed);
  counters.nanoseconds.fetch_add(static_cast<std::uint64_t>(std::max<std::int64_t>(nanoseconds, 0)),
                                 std::memory_order_relaxed);
}

void RpcMetrics::Render(PrometheusText& page) const {
  std::vector<const Counters*> all;
  for (const auto& [path, counters] : known_) all.push_back(counters.get());
  {
    absl::MutexLock lock(&mutex_);
    for (const auto& [path, counters] : others_) all.push_back(counters.get());
  }
  std::sort(all.begin(), all.end(), [](const Counters* a, const Counters* b) {
    return std::tie(a->name.service, a->name.method) < std::tie(b->name.service, b->name.method);
  });
  using Type = PrometheusText::Type;
  const auto per_method = [&](absl::string_view name, Type type, absl::string_view help,
                              auto value) {
    page.Family(name, type, help);
    for (const Counters* c : all) {
      page.Sample(name,
                  {{"grpc_method", c->name.method},
                   {"grpc_service", c->name.service},
                   {"grpc_type", TypeLabel(c->name.type)}},
                  value(*c));
    }
  };
  per_method("grpc_server_started_total", Type::kCounter,
             "Total number of RPCs started on the server.",
             [](const Counters& c) { return c.started.load(std::memory_order_relaxed); });
  page.Family("grpc_server_handled_total", Type::kCounter,
              "Total number of RPCs completed on the server, regardless of success or failure.");
  for (const Counters* c : all) {
    for (int code = 0; code < kStatusCodeCount; ++code) {
      page.Sample("grpc_server_handled_total",
                  {{"grpc_method", c->name.method},
                   {"grpc_service", c->name.service},
                   {"grpc_type", TypeLabel(c->name.type)}},
                  {"grpc_code", kCodeNames[code]},
                  c->handled[code].load(std::memory_order_relaxed));
    }
  }
  per_method("grpc_server_msg_received_total", Type::kCounter,
             "Total number of RPC stream messages received on the server.",
             [](const Counters& c) { return c.received.load(std::memory_order_relaxed); });
  per_method("grpc_server_msg_sent_total", Type::kCounter,
             "Total number of gRPC stream messages sent by the server.",
             [](const Counters& c) { return c.sent.load(std::memory_order_relaxed); });
  per_method("motionq_rpcs_in_flight", Type::kGauge,
             "RPCs started on the server and not yet completed.", [](const Counters& c) {
               return static_cast<double>(c.in_flight.load(std::memory_order_relaxed));
             });

  page.Family("grpc_server_handling_seconds", Type::kHistogram,
              "Histogram of response latency (seconds) of gRPC that had been application-level "
              "handled by the server.");
  for (const Counters* c : all) {
    std::uint64_t cumulative = 0;
    for (std::size_t b = 0; b < c->buckets.size(); ++b) {
      cumulative += c->buckets[b].load(std::memory_order_relaxed);
      const std::string bound = b < kHandlingSecondsBounds.size()
                                    ? FormatBound(kHandlingSecondsBounds[b])
                                    : std::string("+Inf");
      page.Sample("grpc_server_handling_seconds_bucket",
                  {{"grpc_method", c->name.method},
                   {"grpc_service", c->name.service},
                   {"grpc_type", TypeLabel(c->name.type)}},
                  {"le", bound}, cumulative);
    }
    const std::initializer_list<Label> method = {{"grpc_method", c->name.method},
                                                 {"grpc_service", c->name.service},
                                                 {"grpc_type", TypeLabel(c->name.type)}};
    page.Sample("grpc_server_handling_seconds_sum", method,
                static_cast<double>(c->nanoseconds.load(std::memory_order_relaxed)) * 1e-9);
    page.Sample("grpc_server_handling_seconds_count", method, cumulative);
  }
}

grpc::experimental::Interceptor* RpcMetricsInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  const char* path = info->method();
  return new RpcMetricsInterceptor(metrics_.For(
      path != nullptr ? absl::string_view(path) : absl::string_view("?"), TypeOf(info->type())));
}

}  // namespace motionq::server::metrics
