// Token authentication: the tokens file parser, and a real server on loopback whose every
// motionq method refuses a call without a valid token, refuses write calls to read tokens,
// and keeps the health service open.
#include "server/auth.h"

#include <gmock/gmock.h>
#include <google/protobuf/descriptor.h>
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/support/channel_arguments.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>

#include "client/channel_credentials.h"
#include "motionq/v1/admin.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"
#include "server/call_policy.h"
#include "tests/server/security_test_util.h"
#include "tests/server/server_test_util.h"

namespace motionq::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kReadToken[] = "read-token-0123456789abcdef";
constexpr char kWriteToken[] = "write-token-0123456789abcdef";

TEST(TokenTableTest, ParsesTokensRolesCommentsAndCrlf) {
  const auto table = TokenTable::Parse(
      "# motionq tokens\r\n"
      "\n"
      "read-token-0123456789abcdef read   # the clinic's viewer\r\n"
      "\twrite-token-0123456789abcdef\tWRITE\n",
      "tokens");
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_EQ(table->size(), 2u);
  EXPECT_EQ(table->RoleOf(kReadToken), Role::kRead);
  EXPECT_EQ(table->RoleOf(kWriteToken), Role::kWrite);
  EXPECT_EQ(table->RoleOf("read-token-0123456789abcde"), std::nullopt);  // a prefix
  EXPECT_EQ(table->RoleOf("read-token-0123456789abcdeff"), std::nullopt);
  EXPECT_EQ(table->RoleOf(""), std::nullopt);
}

TEST(TokenTableTest, RejectsMalformedLinesNamingTheLineButNotTheToken) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const Case cases[] = {
      {"secret-token-aaaaaaaaaaaa\n", "tokens:1: expected \"TOKEN ROLE\" (2 fields), got 1"},
      {"# ok\nsecret-token-aaaaaaaaaaaa read extra\n", "tokens:2: expected \"TOKEN ROLE\""},
      {"secret-token-aaaaaaaaaaaa admin\n", "tokens:1: expected role read or write, got \"admin\""},
      {"secret read\n", "tokens:1: token is 6 characters long, expected 16 to 512"},
      {"secret-token-\x01"
       "aaaaaaaaaaa read\n",
       "tokens:1: token holds a character"},
      {"secret-token-aaaaaaaaaaaa read\n\nsecret-token-aaaaaaaaaaaa write\n",
       "tokens:3: duplicate token (also on line 1)"},
      {"# nothing here\n\n", "tokens: no tokens"},
      {"", "tokens: no tokens"},
  };
  for (const Case& c : cases) {
    const auto table = TokenTable::Parse(c.text, "tokens");
    ASSERT_FALSE(table.ok()) << c.text;
    EXPECT_EQ(table.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(table.status().message()), HasSubstr(c.expected)) << c.text;
    EXPECT_THAT(std::string(table.status().message()), Not(HasSubstr("secret"))) << c.text;
  }
}

TEST(ReadTokensFileTest, WarnsWhenOthersCanReadTheFile) {
  testing::TempDir dir;
  const auto path = dir.path() / "tokens";
  testing::WriteFileOrFail(path, std::string(kReadToken) + " read\n", 0600);
  std::string warning = "stale";
  ASSERT_TRUE(ReadTokensFile(path.string(), &warning).ok());
  EXPECT_EQ(warning, "");

  testing::WriteFileOrFail(path, std::string(kReadToken) + " read\n", 0644);
  ASSERT_TRUE(ReadTokensFile(path.string(), &warning).ok());
  EXPECT_THAT(warning, HasSubstr("mode 0644"));
  EXPECT_THAT(warning, HasSubstr("chmod 600"));
  EXPECT_THAT(warning, Not(HasSubstr(kReadToken)));
}

TEST(ReadTokensFileTest, MissingFileIsNotFoundAndBadLinesNameThePath) {
  testing::TempDir dir;
  const auto missing = ReadTokensFile((dir.path() / "absent").string());
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("absent"));

  const auto path = dir.path() / "tokens";
  testing::WriteFileOrFail(path, "x y z\n", 0600);
  const auto bad = ReadTokensFile(path.string());
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr(path.string() + ":1:"));
}

// --- a real server with tokens ----------------------------------------------------------------

class AuthServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto tokens = dir_.path() / "tokens";
    testing::WriteFileOrFail(tokens, absl::StrCat(kReadToken, " read\n", kWriteToken, " write\n"),
                             0600);
    SecurityOptions security;
    security.tokens_file = tokens.string();
    server_ = std::make_unique<testing::SecuredServer>((dir_.path() / "db").string(), security);
    ASSERT_TRUE(server_->started());
    channel_ = grpc::CreateChannel(absl::StrCat("127.0.0.1:", server_->port()),
                                   grpc::InsecureChannelCredentials());
    ingest_ = v1::IngestService::NewStub(channel_);
    admin_ = v1::AdminService::NewStub(channel_);
  }

  // Every method of the three motionq services, from their descriptors, so that a method added
  // later without a role check fails these tests.
  static std::vector<std::string> AllMethods() {
    std::vector<std::string> methods;
    for (const char* name :
         {"motionq.v1.IngestService", "motionq.v1.QueryService", "motionq.v1.AdminService"}) {
      const google::protobuf::ServiceDescriptor* service =
          google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(name);
      EXPECT_NE(service, nullptr) << name;
      if (service == nullptr) continue;
      for (int i = 0; i < service->method_count(); ++i) {
        methods.push_back(absl::StrCat("/", service->full_name(), "/", service->method(i)->name()));
      }
    }
    return methods;
  }

  std::uint64_t ClipCount() {
    grpc::ClientContext context;
    context.AddMetadata("authorization", absl::StrCat("Bearer ", kWriteToken));
    v1::GetStatsResponse stats;
    const grpc::Status status = admin_->GetStats(&context, {}, &stats);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return stats.clip_count();
  }

  testing::TempDir dir_;
  std::unique_ptr<testing::SecuredServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::IngestService::Stub> ingest_;
  std::unique_ptr<v1::AdminService::Stub> admin_;
};

TEST_F(AuthServerTest, TheCallPolicyTableNamesEveryMethodOnce) {
  const std::vector<std::string> methods = AllMethods();
  std::set<std::string_view> listed;
  for (const CallPolicy& policy : CallPolicies()) {
    EXPECT_TRUE(listed.insert(policy.method).second) << "listed twice: " << policy.method;
    EXPECT_NE(std::find(methods.begin(), methods.end(), policy.method), methods.end())
        << "no such method: " << policy.method;
  }
  EXPECT_EQ(listed.size(), methods.size());
  for (const std::string& method : methods) {
    EXPECT_NE(FindCallPolicy(method), nullptr) << "no policy for " << method;
  }
  EXPECT_EQ(FindCallPolicy("/grpc.health.v1.Health/Check"), nullptr);
}

TEST_F(AuthServerTest, EveryMethodRefusesMissingOrUnknownTokens) {
  const std::vector<std::string> methods = AllMethods();
  ASSERT_EQ(methods.size(), 15u);
  for (const std::string& method : methods) {
    grpc::Status status = testing::RawCall(channel_, method, "");
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << method;
    EXPECT_THAT(status.error_message(), HasSubstr("authorization")) << method;

    status = testing::RawCall(channel_, method, "", "not-a-known-token-at-all");
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << method;
    EXPECT_EQ(status.error_message(), "unknown token") << method;
  }
}

TEST_F(AuthServerTest, MalformedAuthorizationHeadersAreUnauthenticated) {
  for (const std::string& value : {std::string("Basic ") + kWriteToken, std::string(kWriteToken),
                                   std::string("Bearer "), std::string("Bearer  ") + kWriteToken}) {
    grpc::ClientContext context;
    context.AddMetadata("authorization", value);
    v1::ListClipsResponse response;
    const grpc::Status status = ingest_->ListClips(&context, {}, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << value;
    EXPECT_THAT(status.error_message(), Not(HasSubstr(kWriteToken)));
  }
  grpc::ClientContext lowercase_scheme;
  lowercase_scheme.AddMetadata("authorization", absl::StrCat("bearer ", kReadToken));
  v1::ListClipsResponse response;
  EXPECT_TRUE(ingest_->ListClips(&lowercase_scheme, {}, &response).ok());
}

TEST_F(AuthServerTest, ReadTokenReadsButCannotWrite) {
  // Write methods: refused before the handler runs (which would reject these empty requests
  // with INVALID_ARGUMENT or act on them).
  for (const char* method :
       {"/motionq.v1.IngestService/RegisterSkeleton", "/motionq.v1.IngestService/UploadClip",
        "/motionq.v1.IngestService/DeleteClip", "/motionq.v1.AdminService/TrainCodebook",
        "/motionq.v1.AdminService/GetStats", "/motionq.v1.AdminService/Backup"}) {
    const grpc::Status status = testing::RawCall(channel_, method, "", kReadToken);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::PERMISSION_DENIED) << method;
    EXPECT_EQ(status.error_message(), "this call needs a write token");
  }
  EXPECT_EQ(ClipCount(), 0u);

  // Read methods get through to the handler: an empty list, NOT_FOUND for an unknown clip.
  grpc::Status status =
      testing::RawCall(channel_, "/motionq.v1.IngestService/ListClips", "", kReadToken);
  EXPECT_TRUE(status.ok()) << status.error_message();
  v1::GetClipRequest get;
  get.set_clip_id(12345);
  status = testing::RawCall(channel_, "/motionq.v1.IngestService/GetClip", get.SerializeAsString(),
                            kReadToken);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND) << status.error_message();
  status = testing::RawCall(channel_, "/motionq.v1.QueryService/SearchById",
                            get.SerializeAsString(), kReadToken);
  EXPECT_NE(status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(status.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  // Segment search is reading: NOT_FOUND for the unknown clip.
  status = testing::RawCall(channel_, "/motionq.v1.QueryService/FindSegments",
                            get.SerializeAsString(), kReadToken);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND) << status.error_message();
  // Getting stored data back is reading too.
  status = testing::RawCall(channel_, "/motionq.v1.IngestService/ExportClip",
                            get.SerializeAsString(), kReadToken);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND) << status.error_message();
  status = testing::RawCall(channel_, "/motionq.v1.IngestService/GetSkeleton",
                            get.SerializeAsString(), kReadToken);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND) << status.error_message();
}

TEST_F(AuthServerTest, WriteTokenWritesAndReads) {
  grpc::ClientContext register_context;
  register_context.AddMetadata("authorization", absl::StrCat("Bearer ", kWriteToken));
  v1::RegisterSkeletonRequest register_request;
  register_request.set_asf_text(testing::ReadTestData("07.asf"));
  v1::RegisterSkeletonResponse skeleton;
  ASSERT_TRUE(ingest_->RegisterSkeleton(&register_context, register_request, &skeleton).ok());

  grpc::ClientContext upload_context;
  upload_context.AddMetadata("authorization", absl::StrCat("Bearer ", kWriteToken));
  v1::UploadClipResponse uploaded;
  v1::UploadClipResponse* response = &uploaded;
  auto writer = ingest_->UploadClip(&upload_context, response);
  v1::UploadClipRequest request;
  *request.mutable_metadata() =
      testing::ClipMetadataFor("07_01.amc", skeleton.skeleton_id(), "walk");
  ASSERT_TRUE(writer->Write(request));
  request.set_amc_chunk(testing::ReadTestData("07_01.amc"));
  ASSERT_TRUE(writer->Write(request));
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(ClipCount(), 1u);

  grpc::ClientContext list_context;  // write implies read
  list_context.AddMetadata("authorization", absl::StrCat("Bearer ", kWriteToken));
  v1::ListClipsResponse list;
  ASSERT_TRUE(ingest_->ListClips(&list_context, {}, &list).ok());
  EXPECT_EQ(list.clips_size(), 1);

  // A read token cannot delete it.
  grpc::ClientContext delete_context;
  delete_context.AddMetadata("authorization", absl::StrCat("Bearer ", kReadToken));
  v1::DeleteClipRequest delete_request;
  delete_request.set_clip_id(uploaded.clip_id());
  v1::DeleteClipResponse deleted;
  EXPECT_EQ(ingest_->DeleteClip(&delete_context, delete_request, &deleted).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(ClipCount(), 1u);
}

// The client's token interceptor (client/channel_credentials.h) on a plaintext loopback
// channel: every call carries the token without per-call code.
TEST_F(AuthServerTest, ClientTokenInterceptorAuthenticatesEveryCall) {
  auto made = client::MakeChannelSecurity({kReadToken, "", "", ""});
  ASSERT_TRUE(made.ok()) << made.status();
  auto channel = grpc::experimental::CreateCustomChannelWithInterceptors(
      absl::StrCat("127.0.0.1:", server_->port()), made->credentials, grpc::ChannelArguments(),
      std::move(made->interceptors));
  auto ingest = v1::IngestService::NewStub(channel);
  auto admin = v1::AdminService::NewStub(channel);
  for (int call = 0; call < 3; ++call) {
    grpc::ClientContext context;
    v1::ListClipsResponse list;
    const grpc::Status status = ingest->ListClips(&context, {}, &list);
    EXPECT_TRUE(status.ok()) << status.error_message();
  }
  grpc::ClientContext context;
  v1::GetStatsResponse stats;
  EXPECT_EQ(admin->GetStats(&context, {}, &stats).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
}

TEST_F(AuthServerTest, HealthServiceStaysOpen) {
  bool serving = false;
  const grpc::Status status = testing::HealthCheck(channel_, &serving);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(serving);
}

TEST_F(AuthServerTest, TokensNeverReachTheLog) {
  std::ostringstream log;
  auto previous = spdlog::default_logger();
  auto capture = std::make_shared<spdlog::logger>(
      "capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
  capture->set_level(spdlog::level::trace);
  spdlog::set_default_logger(capture);
  const std::vector<std::string> methods = AllMethods();
  for (const std::string& token : {std::string(kReadToken), std::string(kWriteToken),
                                   std::string("wrong-token-0123456789abcdef")}) {
    for (const std::string& method : methods) testing::RawCall(channel_, method, "", token);
  }
  spdlog::set_default_logger(previous);
  // The capture saw the calls (each logs one line when it ends), refused ones included...
  const std::string text = log.str();
  std::size_t logged = 0;
  for (std::size_t at = text.find("rpc method="); at != std::string::npos;
       at = text.find("rpc method=", at + 1)) {
    ++logged;
  }
  EXPECT_EQ(logged, 3 * methods.size()) << text;
  EXPECT_THAT(text, HasSubstr("code=UNAUTHENTICATED"));
  EXPECT_THAT(text, HasSubstr("code=PERMISSION_DENIED"));
  // ...and never a token.
  EXPECT_THAT(text, Not(HasSubstr("token-0123456789abcdef")));
}

}  // namespace
}  // namespace motionq::server
