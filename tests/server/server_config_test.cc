#include "server/server_config.h"

#include <gtest/gtest.h>

#include <map>

namespace motionq::server {
namespace {

using Env = std::map<std::string, std::string>;

absl::StatusOr<ServerConfig> Parse(const std::vector<std::string>& args, const Env& env = {}) {
  return ParseServerConfig(args, [&env](const std::string& name) -> std::optional<std::string> {
    auto it = env.find(name);
    if (it == env.end()) return std::nullopt;
    return it->second;
  });
}

TEST(ServerConfigTest, Defaults) {
  auto config = Parse({});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->server.listen, "127.0.0.1:50051");
  EXPECT_EQ(config->server.engine.db_path, "./motionq.db");
  EXPECT_EQ(config->server.engine.default_codebook_path, DefaultCodebookPath());
  EXPECT_TRUE(config->server.engine.retain_raw_amc);
  EXPECT_EQ(config->log_level, "info");
  EXPECT_EQ(config->log_format, LogFormat::kText);
  EXPECT_EQ(config->server.metrics_listen, "");
}

TEST(ServerConfigTest, MetricsAddressAndLogFormat) {
  auto config = Parse({"--metrics-listen", "127.0.0.1:9464", "--log-format=json"});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->server.metrics_listen, "127.0.0.1:9464");
  EXPECT_EQ(config->log_format, LogFormat::kJson);
  config = Parse({}, {{"MOTIONQ_METRICS_LISTEN", "0.0.0.0:9464"}, {"MOTIONQ_LOG_FORMAT", "json"}});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->server.metrics_listen, "0.0.0.0:9464");
  EXPECT_EQ(config->log_format, LogFormat::kJson);
  auto bad = Parse({"--log-format", "xml"});
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("--log-format"), std::string::npos) << bad.status();
}

TEST(ServerConfigTest, FlagsOverrideEnvironment) {
  auto config = Parse({"--listen", "0.0.0.0:6000", "--db=/data/m.db", "--retain-raw", "off",
                       "--max-upload-bytes", "1000"},
                      {{"MOTIONQ_LISTEN", "127.0.0.1:1"},
                       {"MOTIONQ_LOG_LEVEL", "warn"},
                       {"MOTIONQ_CODEBOOK", "/cb.pb"},
                       {"MOTIONQ_SHUTDOWN_GRACE_SECONDS", "3"}});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->server.listen, "0.0.0.0:6000");
  EXPECT_EQ(config->server.engine.db_path, "/data/m.db");
  EXPECT_FALSE(config->server.engine.retain_raw_amc);
  EXPECT_EQ(config->server.engine.max_upload_bytes, 1000u);
  EXPECT_EQ(config->server.engine.default_codebook_path, "/cb.pb");
  EXPECT_EQ(config->log_level, "warn");
  EXPECT_EQ(config->shutdown_grace, std::chrono::seconds(3));
}

TEST(ServerConfigTest, BadValuesNameTheirSource) {
  auto bad_flag = Parse({"--max-upload-bytes", "12x"});
  EXPECT_EQ(bad_flag.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad_flag.status().message().find("--max-upload-bytes"), std::string::npos);
  auto bad_env = Parse({}, {{"MOTIONQ_RETAIN_RAW", "maybe"}});
  EXPECT_NE(bad_env.status().message().find("MOTIONQ_RETAIN_RAW"), std::string::npos);
  EXPECT_FALSE(Parse({"--frobnicate", "1"}).ok());
  EXPECT_FALSE(Parse({"--db"}).ok());
  EXPECT_FALSE(Parse({"--log-level", "loud"}).ok());
  EXPECT_FALSE(Parse({"stray"}).ok());
  EXPECT_FALSE(Parse({"--max-concurrent-uploads", "10001"}).ok());
  EXPECT_FALSE(Parse({"--listen="}).ok());
  // An empty variable counts as unset.
  EXPECT_EQ(Parse({}, {{"MOTIONQ_DB", ""}})->server.engine.db_path, "./motionq.db");
  EXPECT_TRUE(Parse({"--help"})->show_help);
}

TEST(ServerConfigTest, InsecureStandsAloneOrTakesAValueAndFallsBackOnItsVariable) {
  EXPECT_TRUE(Parse({"--insecure"})->server.security.insecure);
  EXPECT_FALSE(Parse({"--insecure=off"})->server.security.insecure);
  EXPECT_TRUE(Parse({}, {{"MOTIONQ_INSECURE", "on"}})->server.security.insecure);
  EXPECT_FALSE(Parse({}, {{"MOTIONQ_INSECURE", "off"}})->server.security.insecure);
  EXPECT_FALSE(Parse({}, {{"MOTIONQ_INSECURE", "perhaps"}}).ok());
}

TEST(ServerConfigTest, HelpNamesEveryFlagWithItsVariable) {
  const std::string help = ServerHelp();
  for (const char* flag :
       {"--listen", "--db", "--log-level", "--max-upload-bytes", "--codebook", "--retain-raw",
        "--shutdown-grace-seconds", "--max-concurrent-uploads", "--tls-cert", "--tls-key",
        "--tls-client-ca", "--tokens-file", "--insecure", "--log-format", "--metrics-listen"}) {
    EXPECT_NE(help.find(flag), std::string::npos) << flag;
  }
  EXPECT_NE(help.find("MOTIONQ_SHUTDOWN_GRACE_SECONDS"), std::string::npos) << help;
  EXPECT_NE(help.find("default: 127.0.0.1:50051"), std::string::npos) << help;
}

}  // namespace
}  // namespace motionq::server
