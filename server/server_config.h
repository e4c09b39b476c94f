// motionq-server's configuration from command-line flags and environment variables.
//
//   flag                      environment variable         default
//   --listen HOST:PORT        MOTIONQ_LISTEN               127.0.0.1:50051
//   --db PATH                 MOTIONQ_DB                   ./motionq.db
//   --log-level LEVEL         MOTIONQ_LOG_LEVEL            info (trace debug info warn error off)
//   --max-upload-bytes N      MOTIONQ_MAX_UPLOAD_BYTES     67108864 (64 MiB)
//   --codebook PATH           MOTIONQ_CODEBOOK             the shipped data/default_codebook.pb
//   --retain-raw on|off       MOTIONQ_RETAIN_RAW           on
//   --shutdown-grace-seconds  MOTIONQ_SHUTDOWN_GRACE_SECONDS  10
//   --max-concurrent-uploads  MOTIONQ_MAX_CONCURRENT_UPLOADS  4
//   --tls-cert PEM            MOTIONQ_TLS_CERT             none (plaintext)
//   --tls-key PEM             MOTIONQ_TLS_KEY              none
//   --tls-client-ca PEM       MOTIONQ_TLS_CLIENT_CA        none (no client certificates)
//   --tokens-file PATH        MOTIONQ_TOKENS_FILE          none (no authentication)
//   --insecure                MOTIONQ_INSECURE=on          off
//
// A flag overrides its environment variable. Flags take "--flag value" or "--flag=value";
// --insecure also stands alone.
// Errors are INVALID_ARGUMENT naming the flag or variable. Pure function of its inputs.
#ifndef MOTIONQ_SERVER_SERVER_CONFIG_H_
#define MOTIONQ_SERVER_SERVER_CONFIG_H_

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/server.h"

namespace motionq::server {

struct ServerConfig {
  ServerOptions server;
  std::string log_level = "info";
  std::chrono::milliseconds shutdown_grace{10000};
  bool show_help = false;
};

// The codebook installed into an empty database when --codebook is not given: compiled in
// (MOTIONQ_DEFAULT_CODEBOOK).
std::string DefaultCodebookPath();

// `args` excludes the program name; `getenv` returns the variable's value if it is set.
absl::StatusOr<ServerConfig> ParseServerConfig(
    const std::vector<std::string>& args,
    const std::function<std::optional<std::string>(const std::string&)>& getenv);

// The --help text.
std::string ServerUsage();

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_SERVER_CONFIG_H_
