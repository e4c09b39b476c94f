// ServerSecurity: everything motionq-server needs to decide who may talk to it, prepared before
// the port is bound: the listening credentials (TLS or plaintext, server/tls.h), the token
// table (server/auth.h) and the exposure check (a non-loopback address needs TLS and tokens, or
// --insecure). RegisterServices puts the services behind token checks when tokens are
// configured and registers them unchanged otherwise.
//
// Errors from Create: those of MakeServerCredentials, ReadTokensFile and CheckTransportPolicy;
// nothing is bound or logged by Create itself (the caller logs description() and warnings()).
//
// Thread safety: immutable after Create. It must outlive the grpc::Server the services were
// registered with, and the registered services must outlive it.
#ifndef MOTIONQ_SERVER_SECURITY_H_
#define MOTIONQ_SERVER_SECURITY_H_

#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "motionq/v1/admin.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"
#include "server/auth.h"
#include "server/authorized_services.h"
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
  bool tokens_enabled() const { return tokens_ != nullptr; }

  void RegisterServices(grpc::ServerBuilder& builder, v1::IngestService::Service* ingest,
                        v1::QueryService::Service* query, v1::AdminService::Service* admin);

  // For the start-up log: the transport and authentication in force (no secrets).
  const std::string& description() const { return description_; }
  // Risks the operator should fix (tokens file permissions, --insecure on a public address).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  ServerSecurity() = default;

  std::shared_ptr<grpc::ServerCredentials> credentials_;
  std::unique_ptr<TokenTable> tokens_;
  std::unique_ptr<AuthorizedIngestService> ingest_;
  std::unique_ptr<AuthorizedQueryService> query_;
  std::unique_ptr<AuthorizedAdminService> admin_;
  std::string description_;
  std::vector<std::string> warnings_;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_SECURITY_H_
