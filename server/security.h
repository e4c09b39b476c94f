// ServerSecurity: everything motionq-server needs to decide who may talk to it, prepared before
// the port is bound: the listening credentials (TLS or plaintext, server/tls.h), the token
// table (server/auth.h; give it to the service front ends, server/guarded_services.h) and the
// exposure check (a non-loopback address needs TLS and tokens, or --insecure).
//
// Errors from Create: those of MakeServerCredentials, ReadTokensFile and CheckTransportPolicy;
// nothing is bound or logged by Create itself (the caller logs description() and warnings()).
//
// Thread safety: immutable after Create; it must outlive the services using its token table.
#ifndef MOTIONQ_SERVER_SECURITY_H_
#define MOTIONQ_SERVER_SECURITY_H_

#include <grpcpp/security/server_credentials.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "server/auth.h"
#include "server/tls.h"

namespace motionq::server {

struct SecurityOptions {
  TlsFiles tls;
  std::string tokens_file;  // --tokens-file; empty: no authentication
  bool insecure = false;    // --insecure: allow a network-facing address without TLS or tokens
};

class ServerSecurity {
 public:
  static absl::StatusOr<std::unique_ptr<ServerSecurity>> Create(std::string_view listen,
                                                                const SecurityOptions& options);

  const std::shared_ptr<grpc::ServerCredentials>& credentials() const { return credentials_; }
  // The token table, or null when no tokens file was given (no authentication).
  const TokenTable* tokens() const { return tokens_.get(); }

  // For the start-up log: the transport and authentication in force (no secrets).
  const std::string& description() const { return description_; }
  // Risks the operator should fix (tokens file permissions, --insecure on a public address).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  ServerSecurity() = default;

  std::shared_ptr<grpc::ServerCredentials> credentials_;
  std::unique_ptr<TokenTable> tokens_;
  std::string description_;
  std::vector<std::string> warnings_;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_SECURITY_H_
