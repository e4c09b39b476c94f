// motionq-server with the hardening options wired in: flags for TLS, tokens, --insecure and the
// concurrent-upload bound; tokens checked by the real MotionqServer; excess clip streams
// answered RESOURCE_EXHAUSTED while everything else is served; the exposure policy enforced
// by the binary.
#include <gmock/gmock.h>
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <optional>
#include <string>

#include "server/server_config.h"
#include "tests/server/security_test_util.h"
#include "tests/server/server_test_util.h"
#include "tests/testing/server_process.h"

namespace motionq::server::testing {
namespace {

using ::testing::HasSubstr;

constexpr char kToken[] = "write-token-0123456789abcdef";

absl::StatusOr<ServerConfig> Parse(const std::vector<std::string>& args,
                                   const std::map<std::string, std::string>& env = {}) {
  return ParseServerConfig(args, [&](const std::string& name) -> std::optional<std::string> {
    const auto found = env.find(name);
    if (found == env.end()) return std::nullopt;
    return found->second;
  });
}

TEST(HardenedConfigTest, ParsesSecurityFlagsAndEnvironment) {
  auto config = Parse({"--tls-cert", "c.pem", "--tls-key=k.pem", "--tls-client-ca", "ca.pem",
                       "--tokens-file", "tokens", "--insecure", "--max-concurrent-uploads", "2"});
  ASSERT_TRUE(config.ok()) << config.status();
  const SecurityOptions& security = config->server.security;
  EXPECT_EQ(security.tls.cert_path, "c.pem");
  EXPECT_EQ(security.tls.key_path, "k.pem");
  EXPECT_EQ(security.tls.client_ca_path, "ca.pem");
  EXPECT_EQ(security.tokens_file, "tokens");
  EXPECT_TRUE(security.insecure);
  EXPECT_EQ(config->server.max_concurrent_uploads, 2);

  config = Parse({}, {{"MOTIONQ_INSECURE", "on"},
                      {"MOTIONQ_TOKENS_FILE", "t"},
                      {"MOTIONQ_MAX_CONCURRENT_UPLOADS", "7"}});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_TRUE(config->server.security.insecure);
  EXPECT_EQ(config->server.security.tokens_file, "t");
  EXPECT_EQ(config->server.max_concurrent_uploads, 7);

  config = Parse({"--insecure=off"}, {{"MOTIONQ_INSECURE", "on"}});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_FALSE(config->server.security.insecure);
  EXPECT_EQ(Parse({}).value().server.max_concurrent_uploads, kDefaultMaxConcurrentUploads);
}

TEST(HardenedConfigTest, RejectsBadValuesNamingTheFlag) {
  auto config = Parse({"--max-concurrent-uploads", "0"});
  EXPECT_EQ(config.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(config.status().message()), HasSubstr("--max-concurrent-uploads"));
  config = Parse({"--insecure=maybe"});
  EXPECT_THAT(std::string(config.status().message()), HasSubstr("--insecure"));
  config = Parse({}, {{"MOTIONQ_INSECURE", "yes please"}});
  EXPECT_THAT(std::string(config.status().message()), HasSubstr("MOTIONQ_INSECURE"));
}

TEST(HardenedServerTest, MotionqServerChecksTokens) {
  TempDir dir;
  const auto tokens = dir.path() / "tokens";
  WriteFileOrFail(tokens, absl::StrCat(kToken, " write\n"), 0600);
  ServerOptions options = TestServerOptions((dir.path() / "motionq.db").string());
  options.security.tokens_file = tokens.string();
  auto server = MotionqServer::Start(options);
  ASSERT_TRUE(server.ok()) << server.status();
  auto channel = grpc::CreateChannel((*server)->address(), grpc::InsecureChannelCredentials());
  EXPECT_EQ(RawCall(channel, "/motionq.v1.IngestService/ListClips", "").error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(RawCall(channel, "/motionq.v1.IngestService/ListClips", "", kToken).ok());
  bool serving = false;
  EXPECT_TRUE(HealthCheck(channel, &serving).ok());
  EXPECT_TRUE(serving);
}

TEST(HardenedServerTest, ExcessUploadsAreResourceExhaustedAndOthersAreServed) {
  TempDir dir;
  ServerOptions options = TestServerOptions((dir.path() / "motionq.db").string());
  options.max_concurrent_uploads = 1;
  options.upload_admission_wait = std::chrono::milliseconds(200);
  const LogCapture log(spdlog::level::debug);  // says when a clip stream is admitted
  TestServer server(options);
  grpc::ClientContext register_context;
  v1::RegisterSkeletonRequest register_request;
  register_request.set_asf_text(ReadTestData("07.asf"));
  v1::RegisterSkeletonResponse skeleton;
  ASSERT_TRUE(
      server.ingest().RegisterSkeleton(&register_context, register_request, &skeleton).ok());
  const std::string amc = ReadTestData("141_01.amc");

  // One upload in progress takes the only place...
  auto holder = std::make_unique<grpc::ClientContext>();
  v1::UploadClipResponse held_response;
  auto held = server.ingest().UploadClip(holder.get(), &held_response);
  v1::UploadClipRequest request;
  *request.mutable_metadata() = ClipMetadataFor("held", skeleton.skeleton_id(), "run");
  ASSERT_TRUE(held->Write(request));
  request.set_amc_chunk(amc.substr(0, 1000));
  ASSERT_TRUE(held->Write(request));
  ASSERT_TRUE(log.WaitFor("clip stream admitted", 1, std::chrono::seconds(30))) << log.Text();

  // ...so another upload and a search by example are refused after a short wait, with a clear
  // message...
  v1::UploadClipResponse refused;
  grpc::Status status = UploadClip(
      server.ingest(), ClipMetadataFor("refused", skeleton.skeleton_id(), "run"), amc, &refused);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("at most 1 at once"));
  v1::ExampleMetadata example;
  example.set_skeleton_id(skeleton.skeleton_id());
  v1::SearchResponse hits;
  status = SearchByExample(server.query(), example, amc, &hits);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  // ...while everything else is served.
  grpc::ClientContext list_context;
  v1::ListClipsResponse list;
  EXPECT_TRUE(server.ingest().ListClips(&list_context, {}, &list).ok());
  bool serving = false;
  EXPECT_TRUE(HealthCheck(server.channel(), &serving).ok());
  EXPECT_TRUE(serving);

  // The place comes back when the upload ends.
  request.set_amc_chunk(amc.substr(1000));
  ASSERT_TRUE(held->Write(request));
  held->WritesDone();
  status = held->Finish();
  ASSERT_TRUE(status.ok()) << status.error_message();
  status = UploadClip(server.ingest(), ClipMetadataFor("after", skeleton.skeleton_id(), "run"), amc,
                      &refused);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(server.ClipCount(), 2u);
}

TEST(HardenedServerTest, BinaryRefusesAPublicPlaintextAddressWithoutInsecure) {
  TempDir dir;
  const std::string db = (dir.path() / "motionq.db").string();
  {
    // Refused before the database is even opened.
    ServerProcess refused(db, {"--listen", "0.0.0.0:0"}, /*expect_listening=*/false);
    EXPECT_EQ(refused.WaitForExit(std::chrono::seconds(30)), 1);
    EXPECT_THAT(refused.log(), HasSubstr("not a loopback address"));
    EXPECT_THAT(refused.log(), HasSubstr("--insecure"));
    EXPECT_FALSE(std::filesystem::exists(db));
  }
  ServerProcess loopback(db);
  ASSERT_FALSE(loopback.address().empty());
  // The security line follows the "listening on" line the constructor waited for.
  EXPECT_TRUE(
      loopback.WaitForLog("security: plaintext (no TLS), loopback only", std::chrono::seconds(10)))
      << loopback.log();
}

}  // namespace
}  // namespace motionq::server::testing
