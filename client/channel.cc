#include "client/channel.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

#include <utility>

#include "absl/status/status.h"

namespace motionq::client {

absl::StatusOr<std::shared_ptr<grpc::Channel>> CreateChannel(const ChannelOptions& options) {
  if (options.target.empty()) {
    return absl::InvalidArgumentError("server address is empty; expected HOST:PORT");
  }
  grpc::ChannelArguments args;
  // Uploads carry whole AMC files in chunks, but responses (a clip's symbol runs, a page of
  // clips with histograms) can exceed the 4 MiB default for long clips.
  args.SetMaxReceiveMessageSize(64 * 1024 * 1024);
  // gRPC's reconnect backoff grows to 2 minutes by default; a client that retries UNAVAILABLE
  // within a deadline of seconds must find a server that came back within about as long.
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 200);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 2000);
  // A failed connection re-resolves the name; the DNS resolver's default spacing of
  // re-resolutions would otherwise hold back the reconnect for seconds.
  args.SetInt(GRPC_ARG_DNS_MIN_TIME_BETWEEN_RESOLUTIONS_MS, 200);
  absl::StatusOr<ChannelSecurity> security = MakeChannelSecurity(options.security);
  if (!security.ok()) return security.status();
  return grpc::experimental::CreateCustomChannelWithInterceptors(
      options.target, security->credentials, args, std::move(security->interceptors));
}

}  // namespace motionq::client
