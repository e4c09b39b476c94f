// Transport security for motionq-server: TLS credentials from PEM files, and the rule for when
// a plaintext listener is allowed.
//
// TLS: --tls-cert (PEM certificate chain) and --tls-key (PEM private key), both or neither;
// --tls-client-ca (PEM CA bundle) additionally requires every client to present a certificate
// signed by that CA (mutual TLS). Errors: INVALID_ARGUMENT for an inconsistent set of files or a
// file that is not PEM, NOT_FOUND / PERMISSION_DENIED for unreadable files, each naming the
// file and the flag. Whether the key matches the certificate is checked by gRPC when it binds.
//
// Exposure policy: a loopback address (127.0.0.0/8, [::1], localhost) may be served in any
// mode. Any other address (0.0.0.0 included) needs both TLS and tokens, since patient data
// must be neither readable on the wire nor open to any caller, unless the operator passes
// --insecure (the start-up log then says what is missing).
//
// Stateless functions, safe from any thread.
#ifndef MOTIONQ_SERVER_TLS_H_
#define MOTIONQ_SERVER_TLS_H_

#include <grpcpp/security/server_credentials.h>

#include <memory>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace motionq::server {

struct TlsFiles {
  std::string cert_path;       // --tls-cert
  std::string key_path;        // --tls-key
  std::string client_ca_path;  // --tls-client-ca; empty: clients are not asked for certificates

  bool enabled() const { return !cert_path.empty() || !key_path.empty(); }
};

// Credentials for the listening port: TLS from `files` when enabled, insecure otherwise.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const TlsFiles& files);

// True for "127.x.y.z:port", "[::1]:port", "localhost:port" (and the same without a port).
bool IsLoopbackAddress(std::string_view listen);

// FAILED_PRECONDITION when `listen` is not loopback, TLS or tokens are missing and `insecure`
// was not given; the message says which flags would make it acceptable.
absl::Status CheckTransportPolicy(std::string_view listen, bool tls, bool tokens, bool insecure);

// One line for the start-up log describing the transport and authentication in force, e.g.
// "plaintext on loopback only, no tokens" (never any secret).
std::string DescribeTransport(std::string_view listen, const TlsFiles& files, bool tokens);

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_TLS_H_
