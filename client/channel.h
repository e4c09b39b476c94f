// The one place where the client turns a server address and its credentials into a gRPC
// channel, so that TLS or token options are added here and nowhere else.
//
// Thread-safe: the returned channel may be shared by any number of threads and stubs.
#ifndef MOTIONQ_CLIENT_CHANNEL_H_
#define MOTIONQ_CLIENT_CHANNEL_H_

#include <grpcpp/channel.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/channel_credentials.h"

namespace motionq::client {

// Address used when none is given (the CLI's --server, MOTIONQ_SERVER).
inline constexpr absl::string_view kDefaultServerAddress = "127.0.0.1:50051";

struct ChannelOptions {
  // "host:port" (any gRPC target string, e.g. "dns:///motionq.example:50051").
  std::string target = std::string(kDefaultServerAddress);
  // TLS files and bearer token (client/channel_credentials.h); empty: plaintext, no token.
  ChannelSecurityOptions security;
};

// Creates a channel without connecting: connection errors surface on the first call.
// INVALID_ARGUMENT for an empty target or an inconsistent security set; NOT_FOUND or
// PERMISSION_DENIED for a TLS file that cannot be read.
absl::StatusOr<std::shared_ptr<grpc::Channel>> CreateChannel(const ChannelOptions& options);

}  // namespace motionq::client

#endif  // MOTIONQ_CLIENT_CHANNEL_H_
