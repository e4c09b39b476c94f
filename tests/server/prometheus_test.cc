// A real Prometheus (Debian's prometheus package) scrapes a live motionq server on loopback
// while it serves uploads and searches; the counts read back through Prometheus's HTTP query
// API must equal the calls made. Everything stays on 127.0.0.1; Prometheus runs from a
// temporary folder (configuration and time-series data) that the test removes.
#include <arpa/inet.h>
#include <fcntl.h>
#include <grpcpp/client_context.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "tests/server/server_test_util.h"
#include "tests/testing/subprocess.h"
#include "util/file.h"

// Last: through <resolv.h> it defines the macro _res, which Eigen's headers use as a name.
#include <httplib.h>

#if !defined(MOTIONQ_PROMETHEUS) || !defined(MOTIONQ_PROMTOOL)
#error "MOTIONQ_PROMETHEUS and MOTIONQ_PROMTOOL must name the binaries (empty when not found)"
#endif

namespace motionq::server::testing {
namespace {

using ::motionq::testing::PickFreePort;
using ::motionq::testing::WaitForChild;

constexpr char kRendered[] = "metrics page rendered";

// Prometheus as a child process, its output in a log file; stopped (SIGTERM, then SIGKILL)
// on destruction.
class PrometheusProcess {
 public:
  PrometheusProcess(const std::filesystem::path& dir, int web_port, const std::string& target) {
    const std::filesystem::path config = dir / "prometheus.yml";
    std::ofstream(config) << "global:\n"
                          << "  scrape_interval: 1s\n"
                          << "  scrape_timeout: 1s\n"
                          << "scrape_configs:\n"
                          << "  - job_name: motionq\n"
                          << "    static_configs:\n"
                          << "      - targets: ['" << target << "']\n";
    log_path_ = dir / "prometheus.log";
    std::vector<std::string> args = {MOTIONQ_PROMETHEUS, "--config.file=" + config.string(),
                                     "--storage.tsdb.path=" + (dir / "data").string(),
                                     absl::StrCat("--web.listen-address=127.0.0.1:", web_port),
                                     "--log.level=warn"};
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
      const int log = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      ::dup2(log, STDOUT_FILENO);
      ::dup2(log, STDERR_FILENO);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }

  ~PrometheusProcess() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    if (WaitForChild(pid_, std::chrono::seconds(5)) >= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }

  std::string log() const { return ReadFile(log_path_.string()).value_or(""); }

 private:
  pid_t pid_ = -1;
  std::filesystem::path log_path_;
};

// The value of an instant query that yields one sample; -1 when it yields none.
double Query(httplib::Client& client, const std::string& expression) {
  auto response = client.Get("/api/v1/query", {{"query", expression}}, httplib::Headers());
  if (!response || response->status != 200) return -1;
  const nlohmann::json body = nlohmann::json::parse(response->body, nullptr, false);
  if (body.is_discarded() || body.value("status", "") != "success") return -1;
  const nlohmann::json& result = body["data"]["result"];
  if (!result.is_array() || result.size() != 1) return -1;
  return std::stod(result[0]["value"][1].get<std::string>());
}

// Runs `promtool ARGS < input` and returns its exit status; `output` gets what it printed.
int RunPromtool(const std::string& args, const std::filesystem::path& input, std::string* output) {
  const std::filesystem::path printed =
      std::filesystem::temp_directory_path() / absl::StrCat("promtool-", ::getpid(), ".out");
  const int status = std::system(absl::StrCat("'", MOTIONQ_PROMTOOL, "' ", args, " < '",
                                              input.string(), "' > '", printed.string(), "' 2>&1")
                                     .c_str());
  *output = ReadFileOrFail(printed);
  std::filesystem::remove(printed);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(PrometheusTest, PromtoolFindsNothingToCorrectInTheMetricsOrTheSampleConfig) {
  ASSERT_NE(std::string(MOTIONQ_PROMTOOL), "")
      << "promtool (Debian's prometheus package) was not found: run scripts/install-deps.sh";
  spdlog::set_level(spdlog::level::warn);
  TempDir dir;
  ServerOptions options = TestServerOptions((dir.path() / "motionq.db").string());
  options.metrics_listen = "127.0.0.1:0";
  TestServer server(options);
  v1::ClipMetadata metadata;
  metadata.set_name("07_01.amc");
  metadata.set_asf_text(ReadTestData("07.asf"));
  v1::UploadClipResponse uploaded;
  ASSERT_TRUE(UploadClip(server.ingest(), metadata, ReadTestData("07_01.amc"), &uploaded).ok());
  const std::string url = server.server().metrics_url();
  httplib::Client client(url.substr(0, url.rfind('/')));
  auto page = client.Get("/metrics");
  ASSERT_TRUE(page && page->status == 200);
  const std::filesystem::path page_file = dir.path() / "metrics.txt";
  std::ofstream(page_file) << page->body;
  std::string output;
  // The linter of the exposition format and of Prometheus's naming conventions.
  EXPECT_EQ(RunPromtool("check metrics", page_file, &output), 0) << output;
  EXPECT_EQ(output, "");
  const std::filesystem::path config =
      std::filesystem::path(MOTIONQ_SOURCE_DIR) / "docker" / "prometheus.yml";
  EXPECT_EQ(RunPromtool("check config " + config.string(), "/dev/null", &output), 0) << output;
}

TEST(PrometheusTest, CountsReadBackThroughPrometheusEqualTheCallsMade) {
  ASSERT_NE(std::string(MOTIONQ_PROMETHEUS), "")
      << "the prometheus binary was not found at configure time: run scripts/install-deps.sh";
  // The endpoint logs each page it renders: the scrapes are the events this test waits for.
  const LogCapture log(spdlog::level::debug);
  TempDir dir;
  ServerOptions options = TestServerOptions((dir.path() / "motionq.db").string());
  options.metrics_listen = "127.0.0.1:0";
  TestServer server(options);
  const std::string metrics = server.server().metrics_url();
  const std::string target = metrics.substr(std::string("http://").size(),
                                            metrics.size() - std::string("http:///metrics").size());

  const int web_port = PickFreePort();
  PrometheusProcess prometheus(dir.path(), web_port, target);
  httplib::Client client("127.0.0.1", web_port);
  client.set_connection_timeout(std::chrono::seconds(2));
  // Prometheus scrapes only once it is ready to answer queries.
  ASSERT_TRUE(log.WaitFor(kRendered, 1, std::chrono::seconds(60)))
      << "prometheus never scraped; its log:\n"
      << prometheus.log();
  const auto ready = client.Get("/-/ready");
  ASSERT_TRUE(ready && ready->status == 200) << prometheus.log();

  // The calls, while Prometheus scrapes every second.
  struct Sample {
    const char* amc;
    const char* asf;
  };
  const Sample samples[] = {{"07_01.amc", "07.asf"},
                            {"09_01.amc", "09.asf"},
                            {"16_35.amc", "16.asf"},
                            {"131_07.amc", "131.asf"}};
  constexpr int kUploads = 6, kSearches = 9, kMissing = 4;
  std::vector<std::int64_t> ids;
  double upload_bytes = 0;
  for (int i = 0; i < kUploads; ++i) {
    const Sample& sample = samples[i % 4];
    v1::ClipMetadata metadata;
    metadata.set_name(absl::StrCat("clip-", i));
    metadata.set_asf_text(ReadTestData(sample.asf));
    const std::string amc = ReadTestData(sample.amc);
    v1::UploadClipResponse response;
    ASSERT_TRUE(UploadClip(server.ingest(), metadata, amc, &response).ok());
    ids.push_back(response.clip_id());
    upload_bytes += static_cast<double>(amc.size());
  }
  for (int i = 0; i < kSearches; ++i) {
    grpc::ClientContext context;
    v1::SearchByIdRequest request;
    request.set_clip_id(ids[i % ids.size()]);
    v1::SearchResponse response;
    ASSERT_TRUE(server.query().SearchById(&context, request, &response).ok());
  }
  for (int i = 0; i < kMissing; ++i) {
    grpc::ClientContext context;
    v1::SearchByIdRequest request;
    request.set_clip_id(100000 + i);
    v1::SearchResponse response;
    EXPECT_EQ(server.query().SearchById(&context, request, &response).error_code(),
              grpc::StatusCode::NOT_FOUND);
  }

  const std::string search = "grpc_service=\"motionq.v1.QueryService\",grpc_method=\"SearchById\"";
  const std::string upload = "grpc_service=\"motionq.v1.IngestService\",grpc_method=\"UploadClip\"";
  const std::map<std::string, double> expected = {
      {absl::StrCat("grpc_server_started_total{", search, "}"), kSearches + kMissing},
      {absl::StrCat("grpc_server_handled_total{", search, ",grpc_code=\"OK\"}"), kSearches},
      {absl::StrCat("grpc_server_handled_total{", search, ",grpc_code=\"NotFound\"}"), kMissing},
      {absl::StrCat("grpc_server_handling_seconds_count{", search, "}"), kSearches + kMissing},
      {absl::StrCat("grpc_server_handled_total{", upload, ",grpc_code=\"OK\",grpc_type=\"",
                    "client_stream\"}"),
       kUploads},
      {"motionq_uploads_total", kUploads},
      {"motionq_upload_bytes_total", upload_bytes},
      {"motionq_clips_indexed", kUploads},
      {"up{job=\"motionq\"}", 1},
  };
  // Prometheus answers from its last stored scrape. A page rendered after the calls begins
  // after the next "rendered" line (one may be under way now), and its samples are stored
  // before Prometheus starts the scrape after it: three more pages.
  const int rendered = log.Count(kRendered);
  ASSERT_TRUE(log.WaitFor(kRendered, rendered + 3, std::chrono::seconds(30))) << prometheus.log();
  std::map<std::string, double> seen;
  for (const auto& [query, value] : expected) seen[query] = Query(client, query);
  for (const auto& [query, value] : expected) {
    EXPECT_EQ(seen[query], value) << query;
  }
  // The latency histogram makes a quantile: searches here take well under a second.
  const double p99 = Query(client, absl::StrCat("histogram_quantile(0.99, sum by (le) "
                                                "(grpc_server_handling_seconds_bucket{",
                                                search, "}))"));
  EXPECT_GT(p99, 0);
  EXPECT_LT(p99, 1);
}

}  // namespace
}  // namespace motionq::server::testing
