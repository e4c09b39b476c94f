#include "server/tls.h"

#include <arpa/inet.h>
#include <grpc/grpc_security_constants.h>

#include <algorithm>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "util/file.h"

namespace motionq::server {
namespace {

absl::StatusOr<std::string> ReadPem(const std::string& path, absl::string_view flag,
                                    absl::string_view expected_label) {
  absl::StatusOr<std::string> pem = ReadFile(path);
  if (!pem.ok()) {
    return absl::Status(pem.status().code(), absl::StrCat(flag, " ", pem.status().message()));
  }
  // "-----BEGIN CERTIFICATE-----", "-----BEGIN PRIVATE KEY-----", "-----BEGIN EC PRIVATE KEY-----"
  if (!absl::StrContains(*pem, "-----BEGIN ") || !absl::StrContains(*pem, expected_label)) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, " ", path, ": not a PEM file holding a ", expected_label));
  }
  return pem;
}

// The host part of "host:port", "[v6]:port", or the whole text when there is no port.
absl::string_view HostOf(absl::string_view listen) {
  if (absl::StartsWith(listen, "[")) {
    const auto close = listen.find(']');
    return close == absl::string_view::npos ? listen : listen.substr(1, close - 1);
  }
  if (std::count(listen.begin(), listen.end(), ':') == 1) return listen.substr(0, listen.find(':'));
  return listen;  // a bare IPv6 address or a bare host
}

}  // namespace

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const TlsFiles& files) {
  if (!files.enabled()) {
    if (!files.client_ca_path.empty()) {
      return absl::InvalidArgumentError("--tls-client-ca needs --tls-cert and --tls-key");
    }
    return grpc::InsecureServerCredentials();
  }
  if (files.cert_path.empty() || files.key_path.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key must be given together");
  }
  grpc::SslServerCredentialsOptions options;
  grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
  auto cert = ReadPem(files.cert_path, "--tls-cert", "CERTIFICATE");
  if (!cert.ok()) return cert.status();
  auto key = ReadPem(files.key_path, "--tls-key", "PRIVATE KEY");
  if (!key.ok()) return key.status();
  pair.cert_chain = *std::move(cert);
  pair.private_key = *std::move(key);
  options.pem_key_cert_pairs.push_back(std::move(pair));
  if (!files.client_ca_path.empty()) {
    auto ca = ReadPem(files.client_ca_path, "--tls-client-ca", "CERTIFICATE");
    if (!ca.ok()) return ca.status();
    options.pem_root_certs = *std::move(ca);
    options.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  } else {
    options.client_certificate_request = GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE;
  }
  return grpc::SslServerCredentials(options);
}

bool IsLoopbackAddress(std::string_view listen) {
  const std::string host = absl::AsciiStrToLower(HostOf({listen.data(), listen.size()}));
  if (host == "localhost") return true;
  in_addr v4;
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6;
  if (inet_pton(AF_INET6, host.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

absl::Status CheckTransportPolicy(std::string_view listen, bool tls, bool tokens, bool insecure) {
  if (IsLoopbackAddress(listen) || (tls && tokens) || insecure) return absl::OkStatus();
  std::vector<absl::string_view> missing;
  if (!tls) missing.push_back("TLS (--tls-cert, --tls-key)");
  if (!tokens) missing.push_back("tokens (--tokens-file)");
  return absl::FailedPreconditionError(
      absl::StrCat("refusing to serve ", std::string(listen), " (not a loopback address) without ",
                   absl::StrJoin(missing, " and "),
                   "; configure them, listen on 127.0.0.1, or pass --insecure to accept the risk"));
}

std::string DescribeTransport(std::string_view listen, const TlsFiles& files, bool tokens) {
  std::string transport;
  if (!files.enabled()) {
    transport = "plaintext (no TLS)";
  } else if (files.client_ca_path.empty()) {
    transport = "TLS";
  } else {
    transport = "mutual TLS (client certificates required)";
  }
  return absl::StrCat(transport, IsLoopbackAddress(listen) ? ", loopback only" : ", network-facing",
                      tokens ? ", token authentication on" : ", no authentication");
}

}  // namespace motionq::server
