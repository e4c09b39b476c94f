// Helpers for the authentication and TLS tests: the real MotionqServer over a real database,
// secured as asked; throwaway certificates; raw calls by
// method name (so every method of a service can be tried without its request type).
#ifndef MOTIONQ_TESTS_SERVER_SECURITY_TEST_UTIL_H_
#define MOTIONQ_TESTS_SERVER_SECURITY_TEST_UTIL_H_

#include <grpcpp/channel.h>
#include <grpcpp/security/credentials.h>

#include <filesystem>
#include <memory>
#include <string>

#include "server/security.h"
#include "server/server.h"
#include "tests/testing/files.h"

namespace motionq::server::testing {

using ::motionq::testing::ReadFileOrFail;
using ::motionq::testing::WriteFileOrFail;

// Runs scripts/make-test-certs.sh into `dir` (see that script for the file names).
void MakeTestCerts(const std::filesystem::path& dir);

// MotionqServer over a real database, on 127.0.0.1 with a port the OS chose, secured by
// `security`.
class SecuredServer {
 public:
  SecuredServer(const std::string& db_path, const SecurityOptions& security);
  ~SecuredServer();

  bool started() const { return server_ != nullptr; }
  int port() const { return server_->port(); }

 private:
  std::unique_ptr<MotionqServer> server_;
};

// A call of `method` ("/pkg.Service/Method") of any shape, with raw request bytes as its one
// request message; every response message is read, and `*response` (if not null) is the first.
// `token` (if not empty) goes in as "authorization: Bearer TOKEN". The deadline is 10 s.
grpc::Status RawCall(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                     const std::string& request, const std::string& token = "",
                     std::string* response = nullptr);

// grpc.health.v1.Health/Check for the whole server: the status code of the call, and
// `*serving` whether it reported SERVING.
grpc::Status HealthCheck(const std::shared_ptr<grpc::Channel>& channel, bool* serving);

}  // namespace motionq::server::testing

#endif  // MOTIONQ_TESTS_SERVER_SECURITY_TEST_UTIL_H_
