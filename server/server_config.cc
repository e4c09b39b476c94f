#include "server/server_config.h"

#include <charconv>
#include <map>

#include "absl/strings/str_cat.h"
#include "core/status.h"

#ifndef MOTIONQ_DEFAULT_CODEBOOK
#error "MOTIONQ_DEFAULT_CODEBOOK must name the shipped default codebook file"
#endif

namespace motionq::server {
namespace {

struct Setting {
  const char* flag;
  const char* env;
};

constexpr Setting kSettings[] = {
    {"listen", "MOTIONQ_LISTEN"},
    {"db", "MOTIONQ_DB"},
    {"log-level", "MOTIONQ_LOG_LEVEL"},
    {"max-upload-bytes", "MOTIONQ_MAX_UPLOAD_BYTES"},
    {"codebook", "MOTIONQ_CODEBOOK"},
    {"retain-raw", "MOTIONQ_RETAIN_RAW"},
    {"shutdown-grace-seconds", "MOTIONQ_SHUTDOWN_GRACE_SECONDS"},
    {"max-concurrent-uploads", "MOTIONQ_MAX_CONCURRENT_UPLOADS"},
    {"tls-cert", "MOTIONQ_TLS_CERT"},
    {"tls-key", "MOTIONQ_TLS_KEY"},
    {"tls-client-ca", "MOTIONQ_TLS_CLIENT_CA"},
    {"tokens-file", "MOTIONQ_TOKENS_FILE"},
    {"insecure", "MOTIONQ_INSECURE"},
};

// Flags that may stand alone ("--insecure" means "--insecure=on").
bool IsSwitch(const std::string& flag) { return flag == "insecure"; }

absl::StatusOr<std::uint64_t> ParsePositive(const std::string& what, const std::string& text) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": expected a positive integer, got \"", text, "\""));
  }
  return value;
}

absl::StatusOr<bool> ParseOnOff(const std::string& what, const std::string& text) {
  if (text == "on" || text == "true" || text == "1") return true;
  if (text == "off" || text == "false" || text == "0") return false;
  return absl::InvalidArgumentError(absl::StrCat(what, ": expected on or off, got \"", text, "\""));
}

}  // namespace

std::string DefaultCodebookPath() { return MOTIONQ_DEFAULT_CODEBOOK; }

std::string ServerUsage() {
  return absl::StrCat(
      "usage: motionq-server [flags]\n"
      "  --listen HOST:PORT          address to serve on (MOTIONQ_LISTEN; 127.0.0.1:50051)\n"
      "  --db PATH                   SQLite database file (MOTIONQ_DB; ./motionq.db)\n"
      "  --log-level LEVEL           trace|debug|info|warn|error|off (MOTIONQ_LOG_LEVEL; info)\n"
      "  --max-upload-bytes N        largest AMC upload (MOTIONQ_MAX_UPLOAD_BYTES; 67108864)\n"
      "  --codebook PATH             codebook for an empty database (MOTIONQ_CODEBOOK;\n"
      "                              ",
      DefaultCodebookPath(),
      ")\n"
      "  --retain-raw on|off         keep uploaded AMC bytes (MOTIONQ_RETAIN_RAW; on)\n"
      "  --shutdown-grace-seconds N  time in-flight calls get on SIGTERM/SIGINT\n"
      "                              (MOTIONQ_SHUTDOWN_GRACE_SECONDS; 10)\n"
      "  --max-concurrent-uploads N  clip streams served at once, more get RESOURCE_EXHAUSTED\n"
      "                              (MOTIONQ_MAX_CONCURRENT_UPLOADS; 4)\n"
      "  --tls-cert PEM --tls-key PEM  serve TLS (MOTIONQ_TLS_CERT, MOTIONQ_TLS_KEY)\n"
      "  --tls-client-ca PEM         require client certificates signed by this CA\n"
      "                              (MOTIONQ_TLS_CLIENT_CA)\n"
      "  --tokens-file PATH          require bearer tokens: lines \"TOKEN read|write\"\n"
      "                              (MOTIONQ_TOKENS_FILE)\n"
      "  --insecure                  allow a non-loopback address without TLS and tokens\n"
      "                              (MOTIONQ_INSECURE=on)\n"
      "  --help                      this text\n");
}

absl::StatusOr<ServerConfig> ParseServerConfig(
    const std::vector<std::string>& args,
    const std::function<std::optional<std::string>(const std::string&)>& getenv) {
  ServerConfig config;
  // name -> (value, where it came from, for error messages)
  std::map<std::string, std::pair<std::string, std::string>> values;
  for (const Setting& setting : kSettings) {
    if (auto value = getenv(setting.env)) values[setting.flag] = {*value, setting.env};
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      config.show_help = true;
      return config;
    }
    if (arg.rfind("--", 0) != 0) {
      return absl::InvalidArgumentError(absl::StrCat("unexpected argument \"", arg, "\""));
    }
    std::string name = arg.substr(2);
    std::string value;
    if (const auto equals = name.find('='); equals != std::string::npos) {
      value = name.substr(equals + 1);
      name.resize(equals);
    } else if (IsSwitch(name)) {
      value = "on";
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      return absl::InvalidArgumentError(absl::StrCat("--", name, " needs a value"));
    }
    bool known = false;
    for (const Setting& setting : kSettings) known = known || name == setting.flag;
    if (!known) return absl::InvalidArgumentError(absl::StrCat("unknown flag --", name));
    values[name] = {value, "--" + name};
  }

  engine::EngineOptions& engine = config.server.engine;
  engine.db_path = "./motionq.db";
  engine.default_codebook_path = DefaultCodebookPath();
  for (const auto& [name, entry] : values) {
    const auto& [value, where] = entry;
    if (name == "listen") {
      if (value.empty()) return absl::InvalidArgumentError(where + ": empty address");
      config.server.listen = value;
    } else if (name == "db") {
      if (value.empty()) return absl::InvalidArgumentError(where + ": empty path");
      engine.db_path = value;
    } else if (name == "log-level") {
      static constexpr const char* kLevels[] = {"trace", "debug", "info", "warn", "error", "off"};
      bool valid = false;
      for (const char* level : kLevels) valid = valid || value == level;
      if (!valid) {
        return absl::InvalidArgumentError(absl::StrCat(
            where, ": expected trace, debug, info, warn, error or off, got \"", value, "\""));
      }
      config.log_level = value;
    } else if (name == "max-upload-bytes") {
      MOTIONQ_ASSIGN_OR_RETURN(const std::uint64_t bytes, ParsePositive(where, value));
      engine.max_upload_bytes = static_cast<std::size_t>(bytes);
    } else if (name == "codebook") {
      if (value.empty()) return absl::InvalidArgumentError(where + ": empty path");
      engine.default_codebook_path = value;
    } else if (name == "retain-raw") {
      MOTIONQ_ASSIGN_OR_RETURN(engine.retain_raw_amc, ParseOnOff(where, value));
    } else if (name == "shutdown-grace-seconds") {
      MOTIONQ_ASSIGN_OR_RETURN(const std::uint64_t seconds, ParsePositive(where, value));
      config.shutdown_grace = std::chrono::seconds(seconds);
    } else if (name == "max-concurrent-uploads") {
      MOTIONQ_ASSIGN_OR_RETURN(const std::uint64_t uploads, ParsePositive(where, value));
      if (uploads > 10000) {
        return absl::InvalidArgumentError(absl::StrCat(where, ": at most 10000, got ", value));
      }
      config.server.max_concurrent_uploads = static_cast<int>(uploads);
    } else if (name == "tls-cert") {
      config.server.security.tls.cert_path = value;
    } else if (name == "tls-key") {
      config.server.security.tls.key_path = value;
    } else if (name == "tls-client-ca") {
      config.server.security.tls.client_ca_path = value;
    } else if (name == "tokens-file") {
      config.server.security.tokens_file = value;
    } else if (name == "insecure") {
      MOTIONQ_ASSIGN_OR_RETURN(config.server.security.insecure, ParseOnOff(where, value));
    }
  }
  return config;
}

}  // namespace motionq::server
