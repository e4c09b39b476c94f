// What a client channel needs to reach a secured motionq-server: TLS credentials (the CA that
// signed the server's certificate, optionally a client certificate and key for mutual TLS)
// and a bearer token sent as "authorization: Bearer TOKEN" on every call, over TLS or, for a
// loopback server, plaintext. client/channel.h uses it; nothing else should.
//
// Errors: INVALID_ARGUMENT for an inconsistent set (a certificate without its key, a client
// certificate without a CA, a token with spaces or control characters), NOT_FOUND or
// PERMISSION_DENIED for a file that cannot be read, each naming the flag and the file.
//
// Thread safety: the results may be shared by any number of channels and threads.
#ifndef MOTIONQ_CLIENT_CHANNEL_CREDENTIALS_H_
#define MOTIONQ_CLIENT_CHANNEL_CREDENTIALS_H_

#include <grpcpp/security/credentials.h>
#include <grpcpp/support/client_interceptor.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace motionq::client {

struct ChannelSecurityOptions {
  std::string token;      // --token / MOTIONQ_TOKEN; empty: none
  std::string ca_file;    // --ca-file / MOTIONQ_CA_FILE; non-empty: TLS
  std::string cert_file;  // --cert / MOTIONQ_CERT: client certificate for mutual TLS
  std::string key_file;   // --key / MOTIONQ_KEY: its private key
};

struct ChannelSecurity {
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  // Adds the token to every call (empty without a token).
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
};

absl::StatusOr<ChannelSecurity> MakeChannelSecurity(const ChannelSecurityOptions& options);

}  // namespace motionq::client

#endif  // MOTIONQ_CLIENT_CHANNEL_CREDENTIALS_H_
