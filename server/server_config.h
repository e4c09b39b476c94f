// motionq-server's configuration from command-line flags and environment variables: one table
// (server_config.cc), from which both the parse and the --help text come. Every flag --NAME has
// the environment variable MOTIONQ_NAME (upper case, '-' as '_') as its fallback; a flag
// overrides its variable. Flags take "--flag value" or "--flag=value"; --insecure stands alone.
//
//   flag                      default
//   --listen HOST:PORT        127.0.0.1:50051
//   --db PATH                 ./motionq.db
//   --log-level LEVEL         info (trace debug info warn error off)
//   --log-format FORMAT       text (text json; server/logging.h)
//   --max-upload-bytes N      67108864 (64 MiB)
//   --codebook PATH           the shipped data/default_codebook.pb
//   --retain-raw on|off       on
//   --shutdown-grace-seconds  10
//   --max-concurrent-uploads  4
//   --tls-cert PEM            none (plaintext)
//   --tls-key PEM             none
//   --tls-client-ca PEM       none (no client certificates)
//   --tokens-file PATH        none (no authentication)
//   --insecure                off
//   --metrics-listen HOST:PORT  none (no /metrics endpoint; server/server_metrics.h)
//
// Errors are INVALID_ARGUMENT naming the flag or variable. Pure function of its inputs.
#ifndef MOTIONQ_SERVER_SERVER_CONFIG_H_
#define MOTIONQ_SERVER_SERVER_CONFIG_H_

#include <chrono>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/logging.h"
#include "server/server.h"
#include "util/command_line.h"

namespace motionq::server {

struct ServerConfig {
  ServerOptions server;
  std::string log_level = "info";
  LogFormat log_format = LogFormat::kText;
  std::chrono::milliseconds shutdown_grace{10000};
  bool show_help = false;
};

// The codebook installed into an empty database when --codebook is not given: compiled in
// (MOTIONQ_DEFAULT_CODEBOOK).
std::string DefaultCodebookPath();

// `args` excludes the program name; `getenv` returns a variable's value if it is set.
absl::StatusOr<ServerConfig> ParseServerConfig(const std::vector<std::string>& args,
                                               const Getenv& getenv);

// The --help text.
std::string ServerHelp();
// What motionq-server prints for a configuration error: `message`, the usage line and where to
// find more.
std::string ServerUsageError(absl::string_view message);

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_SERVER_CONFIG_H_
