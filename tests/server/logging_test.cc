// The server's log formats: text by default, one JSON object per line with --log-format json,
// RPC lines carrying method, code, duration and peer; checked on a real server's calls.
#include "server/logging.h"

#include <grpcpp/client_context.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "tests/server/server_test_util.h"

namespace motionq::server {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::StartsWith;

// Logs into `out` in `format` for the life of the object, then back to stderr.
class CapturedLog {
 public:
  explicit CapturedLog(LogFormat format) {
    ConfigureLogging(format, std::make_shared<spdlog::sinks::ostream_sink_mt>(out_),
                     spdlog::level::info);
  }
  ~CapturedLog() {
    ConfigureLogging(LogFormat::kText, std::make_shared<spdlog::sinks::stderr_sink_mt>(),
                     spdlog::level::warn);
  }
  std::vector<std::string> Lines() const {
    return absl::StrSplit(out_.str(), '\n', absl::SkipEmpty());
  }

 private:
  std::ostringstream out_;
};

nlohmann::json ParseLine(const std::string& line) {
  nlohmann::json object = nlohmann::json::parse(line, nullptr, false);
  EXPECT_TRUE(object.is_object()) << "not a JSON object: " << line;
  return object;
}

TEST(LoggingTest, JsonLinesAreOneObjectEachWithEscapedMessages) {
  CapturedLog log(LogFormat::kJson);
  spdlog::info("quote \" backslash \\ newline \n tab \t bell \x07 done");
  spdlog::warn("second");
  spdlog::debug("not logged at info");
  LogRpc(spdlog::level::err,
         {"/motionq.v1.AdminService/Backup", "INTERNAL", 1234567, "ipv6:[::1]:40000"});
  const std::vector<std::string> lines = log.Lines();
  ASSERT_EQ(lines.size(), 3u);
  const nlohmann::json first = ParseLine(lines[0]);
  EXPECT_EQ(first["message"], "quote \" backslash \\ newline \n tab \t bell \x07 done");
  EXPECT_EQ(first["level"], "info");
  EXPECT_THAT(first["time"].get<std::string>(),
              MatchesRegex("20[0-9][0-9]-[01][0-9]-[0-3][0-9]T[0-2][0-9]:[0-5][0-9]:[0-6][0-9]"
                           "\\.[0-9]{6}Z"));
  EXPECT_EQ(ParseLine(lines[1])["level"], "warning");
  const nlohmann::json rpc = ParseLine(lines[2]);
  EXPECT_EQ(rpc["message"], "rpc");
  EXPECT_EQ(rpc["level"], "error");
  EXPECT_EQ(rpc["method"], "/motionq.v1.AdminService/Backup");
  EXPECT_EQ(rpc["code"], "INTERNAL");
  EXPECT_EQ(rpc["duration_us"], 1234567);
  EXPECT_EQ(rpc["peer"], "ipv6:[::1]:40000");
}

TEST(LoggingTest, TextIsTheDefaultFormat) {
  CapturedLog log(LogFormat::kText);
  spdlog::info("plain");
  LogRpc(spdlog::level::info, {"/a.B/C", "OK", 12, "ipv4:127.0.0.1:1"});
  const std::vector<std::string> lines = log.Lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_THAT(lines[0], MatchesRegex("\\[.*\\] \\[motionq-server\\] \\[info\\] plain"));
  EXPECT_THAT(lines[1], HasSubstr("rpc method=/a.B/C code=OK latency_us=12 peer=ipv4:127.0.0.1:1"));
}

TEST(LoggingTest, RealCallsLogMethodCodeDurationAndPeer) {
  testing::TempDir dir;
  CapturedLog log(LogFormat::kJson);
  {
    testing::TestServer server(testing::TestServerOptions((dir.path() / "db").string()));
    grpc::ClientContext context;
    v1::GetClipRequest request;
    request.set_clip_id(7);
    v1::GetClipResponse response;
    EXPECT_EQ(server.ingest().GetClip(&context, request, &response).error_code(),
              grpc::StatusCode::NOT_FOUND);
    grpc::ClientContext search_context;
    v1::SearchByIdRequest search;
    search.set_clip_id(7);
    v1::SearchResponse hits;
    EXPECT_EQ(server.query().SearchById(&search_context, search, &hits).error_code(),
              grpc::StatusCode::NOT_FOUND);
  }
  std::vector<nlohmann::json> rpcs;
  for (const std::string& line : log.Lines()) {
    nlohmann::json object = ParseLine(line);  // every line, not only the RPC ones
    if (object.value("message", "") == "rpc") rpcs.push_back(std::move(object));
  }
  ASSERT_EQ(rpcs.size(), 2u);
  EXPECT_EQ(rpcs[0]["method"], "/motionq.v1.IngestService/GetClip");
  EXPECT_EQ(rpcs[1]["method"], "/motionq.v1.QueryService/SearchById");  // the callback path
  for (const nlohmann::json& rpc : rpcs) {
    EXPECT_EQ(rpc["code"], "NOT_FOUND");
    EXPECT_TRUE(rpc["duration_us"].is_number_integer());
    EXPECT_GE(rpc["duration_us"].get<int>(), 0);
    EXPECT_THAT(rpc["peer"].get<std::string>(), StartsWith("ipv4:127.0.0.1:"));
  }
}

}  // namespace
}  // namespace motionq::server
