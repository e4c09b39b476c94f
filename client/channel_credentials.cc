#include "client/channel_credentials.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "util/file.h"

namespace motionq::client {
namespace {

// The file named by `flag`, with the flag in the error message.
absl::StatusOr<std::string> ReadFlagFile(const std::string& path, const char* flag) {
  absl::StatusOr<std::string> contents = ReadFile(path);
  if (!contents.ok()) {
    return absl::Status(contents.status().code(),
                        absl::StrCat(flag, " ", contents.status().message()));
  }
  return contents;
}

// Adds "authorization: Bearer TOKEN" to the initial metadata of every call.
class TokenInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit TokenInterceptor(const std::string* header) : header_(*header) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->emplace("authorization", header_);
    }
    methods->Proceed();
  }

 private:
  const std::string& header_;
};

class TokenInterceptorFactory : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit TokenInterceptorFactory(const std::string& token) : header_("Bearer " + token) {}

  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo* info) override {
    return new TokenInterceptor(&header_);
  }

 private:
  const std::string header_;
};

}  // namespace

absl::StatusOr<ChannelSecurity> MakeChannelSecurity(const ChannelSecurityOptions& options) {
  ChannelSecurity security;
  if (options.cert_file.empty() != options.key_file.empty()) {
    return absl::InvalidArgumentError("--cert and --key must be given together");
  }
  if (!options.cert_file.empty() && options.ca_file.empty()) {
    return absl::InvalidArgumentError(
        "--cert/--key need --ca-file (the CA that signed the server's certificate)");
  }
  if (options.ca_file.empty()) {
    security.credentials = grpc::InsecureChannelCredentials();
  } else {
    grpc::SslCredentialsOptions tls;
    auto ca = ReadFlagFile(options.ca_file, "--ca-file");
    if (!ca.ok()) return ca.status();
    tls.pem_root_certs = *std::move(ca);
    if (!options.cert_file.empty()) {
      auto cert = ReadFlagFile(options.cert_file, "--cert");
      if (!cert.ok()) return cert.status();
      auto key = ReadFlagFile(options.key_file, "--key");
      if (!key.ok()) return key.status();
      tls.pem_cert_chain = *std::move(cert);
      tls.pem_private_key = *std::move(key);
    }
    security.credentials = grpc::SslCredentials(tls);
  }
  if (!options.token.empty()) {
    for (const char c : options.token) {
      if (c <= ' ' || c >= 0x7f) {
        return absl::InvalidArgumentError(
            "--token holds a space or a character that is not printable ASCII");
      }
    }
    security.interceptors.push_back(std::make_unique<TokenInterceptorFactory>(options.token));
  }
  return security;
}

}  // namespace motionq::client
