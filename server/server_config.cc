#include "server/server_config.h"

#include <cstdint>
#include <memory>

#include "absl/strings/ascii.h"
#include "absl/strings/str_replace.h"

#ifndef MOTIONQ_DEFAULT_CODEBOOK
#error "MOTIONQ_DEFAULT_CODEBOOK must name the shipped default codebook file"
#endif

namespace motionq::server {
namespace {

constexpr OptionName kLogLevels[] = {{"trace"}, {"debug"}, {"info"}, {"warn"}, {"error"}, {"off"}};
constexpr OptionName kLogFormats[] = {{"text"}, {"json"}};

// A configuration and the flag values parsed into it, some of which need converting after the
// parse.
struct Flags {
  ServerConfig config;
  std::int64_t shutdown_grace_seconds = 10;
  std::string log_format = "text";
};

const CLI::Validator kNotEmpty(
    [](std::string& text) { return text.empty() ? std::string("expected a value, got \"\"") : ""; },
    "");

// The one table of the server's flags. Each takes MOTIONQ_<FLAG> as its fallback.
std::unique_ptr<CommandLine> ServerCommandLine(Flags* flags) {
  auto line = std::make_unique<CommandLine>(
      "motionq-server [options]",
      "Serves the motion database over gRPC (ingest, query and admin services, health and "
      "reflection). Every flag may instead be set by its environment variable.");
  CLI::App& app = line->app();
  ServerOptions& server = flags->config.server;
  engine::EngineOptions& engine = server.engine;
  SecurityOptions& security = server.security;
  const auto with_variable = [&line](CLI::Option* option) {
    std::string variable = absl::StrReplaceAll(option->get_lnames().front(), {{"-", "_"}});
    absl::AsciiStrToUpper(&variable);
    line->FallBackOn(option, absl::StrCat("MOTIONQ_", variable));
    return option;
  };
  with_variable(AddText(app, "--listen", &server.listen, "HOST:PORT", "address to serve on"))
      ->check(kNotEmpty);
  with_variable(AddText(app, "--db", &engine.db_path, "PATH", "SQLite database file"))
      ->check(kNotEmpty);
  with_variable(AddChoice(app, "--log-level", &flags->config.log_level, kLogLevels, "LEVEL",
                          "least severe message logged"));
  with_variable(AddChoice(app, "--log-format", &flags->log_format, kLogFormats, "FORMAT",
                          "text for people, json for log collectors (one object per line)"));
  with_variable(AddInteger(app, "--max-upload-bytes", &engine.max_upload_bytes, std::uint64_t{1},
                           std::uint64_t{1} << 40, "N", "largest AMC upload"));
  with_variable(AddText(app, "--codebook", &engine.default_codebook_path, "PATH",
                        "codebook installed into an empty database"))
      ->check(kNotEmpty);
  with_variable(AddOnOff(app, "--retain-raw", &engine.retain_raw_amc,
                         "keep uploaded AMC bytes (compressed) beside the parsed clip"));
  with_variable(AddInteger(app, "--shutdown-grace-seconds", &flags->shutdown_grace_seconds,
                           std::int64_t{1}, std::int64_t{3600}, "N",
                           "time in-flight calls get on SIGTERM or SIGINT"));
  with_variable(AddInteger(app, "--max-concurrent-uploads", &server.max_concurrent_uploads, 1,
                           10000, "N", "clip streams served at once; more get RESOURCE_EXHAUSTED"));
  with_variable(AddText(app, "--tls-cert", &security.tls.cert_path, "PEM",
                        "serve TLS with this certificate (needs --tls-key)"));
  with_variable(AddText(app, "--tls-key", &security.tls.key_path, "PEM", "its private key"));
  with_variable(AddText(app, "--tls-client-ca", &security.tls.client_ca_path, "PEM",
                        "require client certificates signed by this CA"));
  with_variable(AddText(app, "--tokens-file", &security.tokens_file, "PATH",
                        "require bearer tokens: lines \"TOKEN read|write\""));
  with_variable(AddSwitch(app, "--insecure", &security.insecure,
                          "allow a non-loopback address without TLS and tokens"));
  with_variable(AddText(app, "--metrics-listen", &server.metrics_listen, "HOST:PORT",
                        "serve Prometheus metrics at http://HOST:PORT/metrics (https with TLS; "
                        "the exposure rule of --listen applies); off when not given"));
  return line;
}

Flags DefaultFlags() {
  Flags flags;
  flags.config.server.engine.db_path = "./motionq.db";
  flags.config.server.engine.default_codebook_path = DefaultCodebookPath();
  return flags;
}

}  // namespace

std::string DefaultCodebookPath() { return MOTIONQ_DEFAULT_CODEBOOK; }

std::string ServerHelp() {
  Flags flags = DefaultFlags();
  return ServerCommandLine(&flags)->Help();
}

std::string ServerUsageError(absl::string_view message) {
  Flags flags = DefaultFlags();
  return ServerCommandLine(&flags)->UsageError(message);
}

absl::StatusOr<ServerConfig> ParseServerConfig(const std::vector<std::string>& args,
                                               const Getenv& getenv) {
  Flags flags = DefaultFlags();
  std::unique_ptr<CommandLine> line = ServerCommandLine(&flags);
  absl::StatusOr<CommandLine::Outcome> outcome = line->Parse(args, getenv);
  if (!outcome.ok()) return outcome.status();
  flags.config.show_help = *outcome == CommandLine::Outcome::kHelp;
  flags.config.shutdown_grace = std::chrono::seconds(flags.shutdown_grace_seconds);
  flags.config.log_format = flags.log_format == "json" ? LogFormat::kJson : LogFormat::kText;
  return flags.config;
}

}  // namespace motionq::server
