// Prometheus metrics: the text format, the RPC counters, the process figures, and the /metrics
// endpoint of a real server on loopback, scraped over HTTP(S) after real calls.
#include <grpcpp/client_context.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <string>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server/metrics/metrics_endpoint.h"
#include "server/metrics/process_metrics.h"
#include "server/metrics/prometheus_text.h"
#include "server/metrics/rpc_metrics.h"
#include "tests/server/security_test_util.h"
#include "tests/server/server_test_util.h"

// Last: through <resolv.h> it defines the macro _res, which Eigen's headers use as a name.
#include <httplib.h>

namespace motionq::server {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(PrometheusTextTest, FamiliesSamplesAndEscaping) {
  metrics::PrometheusText page;
  page.Family("demo_total", metrics::PrometheusText::Type::kCounter, "Back\\slash and\nnewline.");
  page.Sample("demo_total", {{"path", "a\"b\\c\nd"}, {"code", "OK"}}, std::uint64_t{42});
  page.Sample("demo_total", {}, 2.5);
  page.Sample("demo_total", {{"a", "1"}}, {"le", "+Inf"}, std::uint64_t{7});
  page.Sample("demo_total", {}, std::numeric_limits<double>::infinity());
  page.Sample("demo_total", {}, 3.0);
  EXPECT_EQ(page.text(),
            "# HELP demo_total Back\\\\slash and\\nnewline.\n"
            "# TYPE demo_total counter\n"
            "demo_total{path=\"a\\\"b\\\\c\\nd\",code=\"OK\"} 42\n"
            "demo_total 2.5\n"
            "demo_total{a=\"1\",le=\"+Inf\"} 7\n"
            "demo_total +Inf\n"
            "demo_total 3\n");
}

TEST(PrometheusTextTest, BoundsPrintInTheirShortestForm) {
  EXPECT_EQ(metrics::FormatBound(0.005), "0.005");
  EXPECT_EQ(metrics::FormatBound(0.00025), "0.00025");
  EXPECT_EQ(metrics::FormatBound(1), "1");
  EXPECT_EQ(metrics::FormatBound(300), "300");
  EXPECT_EQ(metrics::FormatBound(std::numeric_limits<double>::infinity()), "+Inf");
}

TEST(ProcessMetricsTest, ParsesProcStatWithAnAwkwardCommandName) {
  // pid (comm) state ppid ... utime=14 stime=15 ... starttime=22 vsize=23 rss=24
  std::string stat = "123 (a (b) c) S";
  for (int field = 4; field <= 52; ++field) {
    const int value = field == 14   ? 250
                      : field == 15 ? 50
                      : field == 22 ? 1000
                      : field == 23 ? 4096000
                      : field == 24 ? 300
                                    : field;
    absl::StrAppend(&stat, " ", value);
  }
  auto figures = metrics::ParseProcStat(stat, 100, 4096, 1'700'000'000);
  ASSERT_TRUE(figures.ok()) << figures.status();
  EXPECT_DOUBLE_EQ(figures->cpu_seconds, 3.0);
  EXPECT_DOUBLE_EQ(figures->start_time_seconds, 1'700'000'010.0);
  EXPECT_EQ(figures->virtual_bytes, 4096000u);
  EXPECT_EQ(figures->resident_bytes, 300u * 4096);

  EXPECT_EQ(metrics::ParseProcStat("123 (x) S 1 2 3", 100, 4096, 0).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(metrics::ParseProcStat("no parenthesis", 100, 4096, 0).status().code(),
            absl::StatusCode::kInvalidArgument);
}

// VmRSS of this process in bytes, from /proc/self/status.
std::uint64_t VmRssBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  }
  return 0;
}

TEST(ProcessMetricsTest, ReadsThisProcess) {
  auto before = metrics::ReadProcessFigures();
  ASSERT_TRUE(before.ok()) << before.status();
  // Burn 0.3 s of this process's CPU time, however busy the machine is.
  const auto cpu_seconds = [] {
    timespec now{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
    return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
  };
  const double spin_until = cpu_seconds() + 0.3;
  volatile double sink = 0;
  while (cpu_seconds() < spin_until) sink = sink + std::sqrt(sink + 2);
  auto after = metrics::ReadProcessFigures();
  ASSERT_TRUE(after.ok()) << after.status();
  EXPECT_GE(after->cpu_seconds - before->cpu_seconds, 0.25);  // clock ticks of 10 ms
  const double rss = static_cast<double>(VmRssBytes());
  EXPECT_NEAR(static_cast<double>(after->resident_bytes), rss, 0.2 * rss);
  EXPECT_GT(after->virtual_bytes, after->resident_bytes);
  const double now = static_cast<double>(std::time(nullptr));
  EXPECT_LE(after->start_time_seconds, now + 1);
  EXPECT_GT(after->start_time_seconds, now - 3600);  // this test binary started just now
  EXPECT_GE(after->open_fds, 3u);
  EXPECT_GE(after->max_fds, after->open_fds);
}

// "name{labels}" -> value for every sample of a page.
std::map<std::string, double> ParsePage(const std::string& page) {
  std::map<std::string, double> samples;
  for (absl::string_view line : absl::StrSplit(page, '\n', absl::SkipEmpty())) {
    if (line.front() == '#') continue;
    const auto space = line.rfind(' ');
    double value = 0;
    EXPECT_TRUE(absl::SimpleAtod(line.substr(space + 1), &value)) << line;
    samples[std::string(line.substr(0, space))] = value;
  }
  return samples;
}

std::string Key(const std::string& family, const std::string& service, const std::string& method,
                const std::string& type, const std::string& extra = "") {
  return absl::StrCat(family, "{grpc_method=\"", method, "\",grpc_service=\"", service,
                      "\",grpc_type=\"", type, "\"", extra, "}");
}

TEST(RpcMetricsTest, KnownMethodsStartAtZeroAndOthersAppearWhenSeen) {
  metrics::RpcMetrics rpcs(metrics::MethodsOfServices({"motionq.v1.QueryService"}));
  metrics::PrometheusText empty;
  rpcs.Render(empty);
  auto samples = ParsePage(empty.text());
  const std::string started =
      Key("grpc_server_started_total", "motionq.v1.QueryService", "SearchById", "unary");
  ASSERT_TRUE(samples.contains(started));
  EXPECT_EQ(samples[started], 0);
  EXPECT_TRUE(samples.contains(Key("grpc_server_handled_total", "grpc.health.v1.Health", "Watch",
                                   "server_stream", ",grpc_code=\"Unauthenticated\"")));

  metrics::RpcMetrics::Counters& search =
      rpcs.For("/motionq.v1.QueryService/SearchById", metrics::RpcType::kUnary);
  for (int i = 0; i < 3; ++i) metrics::RpcMetrics::Started(search);
  metrics::RpcMetrics::Handled(search, 0, 50'000);         // 50 us
  metrics::RpcMetrics::Handled(search, 0, 2'000'000);      // 2 ms
  metrics::RpcMetrics::Handled(search, 5, 4'000'000'000);  // 4 s, NOT_FOUND
  metrics::RpcMetrics::Counters& other = rpcs.For("/acme.Thing/Do", metrics::RpcType::kBidiStream);
  EXPECT_EQ(&other, &rpcs.For("/acme.Thing/Do", metrics::RpcType::kBidiStream));
  metrics::RpcMetrics::Started(other);

  metrics::PrometheusText page;
  rpcs.Render(page);
  samples = ParsePage(page.text());
  EXPECT_EQ(samples[started], 3);
  EXPECT_EQ(samples[Key("grpc_server_handled_total", "motionq.v1.QueryService", "SearchById",
                        "unary", ",grpc_code=\"OK\"")],
            2);
  EXPECT_EQ(samples[Key("grpc_server_handled_total", "motionq.v1.QueryService", "SearchById",
                        "unary", ",grpc_code=\"NotFound\"")],
            1);
  const auto bucket = [&](const std::string& le) {
    return samples[Key("grpc_server_handling_seconds_bucket", "motionq.v1.QueryService",
                       "SearchById", "unary", absl::StrCat(",le=\"", le, "\""))];
  };
  EXPECT_EQ(bucket("0.0001"), 1);
  EXPECT_EQ(bucket("0.001"), 1);
  EXPECT_EQ(bucket("0.0025"), 2);
  EXPECT_EQ(bucket("2.5"), 2);
  EXPECT_EQ(bucket("5"), 3);
  EXPECT_EQ(bucket("+Inf"), 3);
  EXPECT_EQ(samples[Key("grpc_server_handling_seconds_count", "motionq.v1.QueryService",
                        "SearchById", "unary")],
            3);
  EXPECT_NEAR(samples[Key("grpc_server_handling_seconds_sum", "motionq.v1.QueryService",
                          "SearchById", "unary")],
              4.00205, 1e-9);
  EXPECT_EQ(
      samples[Key("motionq_rpcs_in_flight", "motionq.v1.QueryService", "SearchById", "unary")], 0);
  EXPECT_EQ(samples[Key("motionq_rpcs_in_flight", "acme.Thing", "Do", "bidi_stream")], 1);
  EXPECT_EQ(samples[Key("grpc_server_started_total", "acme.Thing", "Do", "bidi_stream")], 1);
}

// --- a real server with /metrics ---------------------------------------------------------------

std::string Scrape(const std::string& url, int* status = nullptr, const std::string& token = "") {
  const auto scheme_end = url.find("://");
  const auto path_start = url.find('/', scheme_end + 3);
  httplib::Client client(url.substr(0, path_start));
  client.set_connection_timeout(std::chrono::seconds(5));
  httplib::Headers headers;
  if (!token.empty()) headers.emplace("Authorization", "Bearer " + token);
  auto response = client.Get(url.substr(path_start).c_str(), headers);
  if (status != nullptr) *status = response ? response->status : -1;
  return response ? response->body : "";
}

class MetricsServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { spdlog::set_level(spdlog::level::warn); }

  static ServerOptions Options(const std::string& db) {
    ServerOptions options = testing::TestServerOptions(db);
    options.metrics_listen = "127.0.0.1:0";
    return options;
  }

  MetricsServerTest() : server_(Options((dir_.path() / "motionq.db").string())) {}

  testing::TempDir dir_;
  testing::TestServer server_;
};

TEST_F(MetricsServerTest, ScrapeCountsEveryCallByMethodAndCode) {
  const std::string url = server_.server().metrics_url();
  ASSERT_THAT(url, StartsWith("http://127.0.0.1:"));
  auto health = grpc::health::v1::Health::NewStub(server_.channel());
  for (int i = 0; i < 3; ++i) {
    grpc::ClientContext context;
    grpc::health::v1::HealthCheckResponse response;
    ASSERT_TRUE(health->Check(&context, {}, &response).ok());
  }
  for (int i = 0; i < 2; ++i) {
    grpc::ClientContext context;
    v1::GetClipRequest request;
    request.set_clip_id(999);
    v1::GetClipResponse response;
    EXPECT_EQ(server_.ingest().GetClip(&context, request, &response).error_code(),
              grpc::StatusCode::NOT_FOUND);
  }
  const std::string amc = testing::ReadTestData("07_01.amc");
  v1::ClipMetadata metadata;
  metadata.set_name("07_01.amc");
  metadata.set_asf_text(testing::ReadTestData("07.asf"));
  v1::UploadClipResponse uploaded;
  constexpr std::size_t kChunk = 64 * 1024;
  ASSERT_TRUE(testing::UploadClip(server_.ingest(), metadata, amc, &uploaded, kChunk).ok());
  v1::ExportClipRequest export_request;
  export_request.set_clip_id(uploaded.clip_id());
  v1::ExportedClip header;
  std::string bytes;
  int chunks = 0;
  ASSERT_TRUE(testing::ExportClip(server_.ingest(), export_request, &header, &bytes, &chunks).ok());

  int status = 0;
  const std::string page = Scrape(url, &status);
  ASSERT_EQ(status, 200);
  std::map<std::string, double> samples = ParsePage(page);
  const std::string kHealth = "grpc.health.v1.Health", kIngest = "motionq.v1.IngestService";
  EXPECT_EQ(samples[Key("grpc_server_started_total", kHealth, "Check", "unary")], 3);
  EXPECT_EQ(
      samples[Key("grpc_server_handled_total", kHealth, "Check", "unary", ",grpc_code=\"OK\"")], 3);
  EXPECT_EQ(samples[Key("grpc_server_handled_total", kIngest, "GetClip", "unary",
                        ",grpc_code=\"NotFound\"")],
            2);
  EXPECT_EQ(
      samples[Key("grpc_server_handled_total", kIngest, "GetClip", "unary", ",grpc_code=\"OK\"")],
      0);
  const double upload_messages = 1 + std::ceil(static_cast<double>(amc.size()) / kChunk);
  EXPECT_EQ(samples[Key("grpc_server_msg_received_total", kIngest, "UploadClip", "client_stream")],
            upload_messages);
  EXPECT_EQ(samples[Key("grpc_server_handled_total", kIngest, "UploadClip", "client_stream",
                        ",grpc_code=\"OK\"")],
            1);
  EXPECT_EQ(samples[Key("grpc_server_msg_sent_total", kIngest, "ExportClip", "server_stream")],
            1 + chunks);
  EXPECT_EQ(samples[Key("grpc_server_handling_seconds_count", kIngest, "GetClip", "unary")], 2);
  EXPECT_EQ(samples[Key("grpc_server_handling_seconds_bucket", kIngest, "GetClip", "unary",
                        ",le=\"+Inf\"")],
            2);
  EXPECT_EQ(samples[Key("motionq_rpcs_in_flight", kIngest, "UploadClip", "client_stream")], 0);
  EXPECT_EQ(samples["motionq_uploads_total"], 1);
  EXPECT_EQ(samples["motionq_upload_bytes_total"], static_cast<double>(amc.size()));
  EXPECT_EQ(samples["motionq_upload_frames_total"], 316);
  EXPECT_EQ(samples["motionq_clips_indexed"], 1);
  EXPECT_EQ(samples["motionq_codebook_active_version"], 1);
  EXPECT_EQ(samples["motionq_clip_streams_in_flight"], 0);
  EXPECT_EQ(samples["motionq_clip_streams_limit"], 4);
  EXPECT_GT(samples["motionq_database_size_bytes"], static_cast<double>(amc.size()) / 4);
  EXPECT_GT(samples["process_resident_memory_bytes"], 1e6);
  EXPECT_GT(samples["process_start_time_seconds"], static_cast<double>(std::time(nullptr)) - 3600);
  EXPECT_THAT(page, HasSubstr("# TYPE grpc_server_handling_seconds histogram\n"));
  EXPECT_THAT(page, HasSubstr("motionq_build_info{version=\""));

  Scrape(url.substr(0, url.size() - std::string("metrics").size()) + "other", &status);
  EXPECT_EQ(status, 404);
}

TEST(MetricsEndpointTest, AddressesAndTheExposureRule) {
  const auto render = [] { return std::string("x 1\n"); };
  auto refused = metrics::MetricsEndpoint::Start({"0.0.0.0:0", {}, nullptr, false}, render);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(refused.status().message(), HasSubstr("--metrics-listen"));
  EXPECT_THAT(refused.status().message(), HasSubstr("--insecure"));
  for (const char* bad : {"127.0.0.1", "127.0.0.1:http", "127.0.0.1:70000", ":9000"}) {
    EXPECT_EQ(metrics::MetricsEndpoint::Start({bad, {}, nullptr, false}, render).status().code(),
              absl::StatusCode::kInvalidArgument)
        << bad;
  }
  auto open = metrics::MetricsEndpoint::Start({"0.0.0.0:0", {}, nullptr, true}, render);
  ASSERT_TRUE(open.ok()) << open.status();
  int status = 0;
  EXPECT_EQ(Scrape(absl::StrCat("http://127.0.0.1:", (*open)->port(), "/metrics"), &status),
            "x 1\n");
  EXPECT_EQ(status, 200);
  // The port is taken now.
  auto taken = metrics::MetricsEndpoint::Start(
      {absl::StrCat("127.0.0.1:", (*open)->port()), {}, nullptr, false}, render);
  EXPECT_EQ(taken.status().code(), absl::StatusCode::kUnavailable);
}

TEST(MetricsEndpointTest, TokensAreRequiredWhenTheServerHasThem) {
  auto tokens = TokenTable::Parse("read-token-0123456789abcdef read\n", "tokens");
  ASSERT_TRUE(tokens.ok());
  auto endpoint = metrics::MetricsEndpoint::Start({"127.0.0.1:0", {}, &*tokens, false},
                                                  [] { return std::string("x 1\n"); });
  ASSERT_TRUE(endpoint.ok()) << endpoint.status();
  int status = 0;
  EXPECT_EQ(Scrape((*endpoint)->url(), &status), "a known bearer token is required\n");
  EXPECT_EQ(status, 401);
  Scrape((*endpoint)->url(), &status, "read-token-0123456789abcdeX");
  EXPECT_EQ(status, 401);
  EXPECT_EQ(Scrape((*endpoint)->url(), &status, "read-token-0123456789abcdef"), "x 1\n");
  EXPECT_EQ(status, 200);
}

TEST(MetricsEndpointTest, TlsFilesMakeItHttps) {
  testing::TempDir certs;
  testing::MakeTestCerts(certs.path());
  const auto cert = [&](const char* name) { return (certs.path() / name).string(); };
  auto endpoint = metrics::MetricsEndpoint::Start(
      {"127.0.0.1:0", {cert("server.pem"), cert("server.key"), ""}, nullptr, false},
      [] { return std::string("x 1\n"); });
  ASSERT_TRUE(endpoint.ok()) << endpoint.status();
  ASSERT_THAT((*endpoint)->url(), StartsWith("https://127.0.0.1:"));
  httplib::SSLClient https("127.0.0.1", (*endpoint)->port());
  https.set_ca_cert_path(cert("ca.pem").c_str());
  https.enable_server_certificate_verification(true);
  auto response = https.Get("/metrics");
  ASSERT_TRUE(response) << httplib::to_string(response.error());
  EXPECT_EQ(response->status, 200);
  EXPECT_EQ(response->body, "x 1\n");
  int status = 0;
  Scrape(absl::StrCat("http://127.0.0.1:", (*endpoint)->port(), "/metrics"), &status);
  EXPECT_NE(status, 200);  // plain HTTP gets no page

  auto bad = metrics::MetricsEndpoint::Start(
      {"127.0.0.1:0", {cert("server.pem"), cert("other-ca.pem"), ""}, nullptr, false},
      [] { return std::string(); });
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(bad.status().message(), HasSubstr("HTTPS"));
}

}  // namespace
}  // namespace motionq::server
