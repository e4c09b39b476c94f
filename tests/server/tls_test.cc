// TLS and mutual TLS on a real server over loopback, with a throwaway CA and certificates made
// by scripts/make-test-certs.sh; the exposure policy for plaintext listeners.
#include "server/tls.h"

#include <gmock/gmock.h>
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "client/channel_credentials.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "server/security.h"
#include "tests/server/security_test_util.h"
#include "tests/server/server_test_util.h"

namespace motionq::server {
namespace {

using ::testing::HasSubstr;

constexpr char kToken[] = "write-token-0123456789abcdef";

TEST(TransportPolicyTest, RecognisesLoopbackAddresses) {
  for (const char* address : {"127.0.0.1:50051", "127.8.9.10:1", "localhost:50051", "LOCALHOST:1",
                              "[::1]:50051", "::1", "127.0.0.1"}) {
    EXPECT_TRUE(IsLoopbackAddress(address)) << address;
  }
  for (const char* address : {"0.0.0.0:50051", "[::]:50051", "10.0.0.1:50051", "example.org:1",
                              "128.0.0.1:1", "", "[::2]:1", "localhost.example.org:1"}) {
    EXPECT_FALSE(IsLoopbackAddress(address)) << address;
  }
}

TEST(TransportPolicyTest, PublicAddressNeedsTlsAndTokensOrInsecure) {
  EXPECT_TRUE(CheckTransportPolicy("127.0.0.1:50051", false, false, false).ok());
  EXPECT_TRUE(CheckTransportPolicy("0.0.0.0:50051", true, true, false).ok());
  EXPECT_TRUE(CheckTransportPolicy("0.0.0.0:50051", false, false, true).ok());

  const absl::Status plaintext = CheckTransportPolicy("0.0.0.0:50051", false, false, false);
  EXPECT_EQ(plaintext.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(plaintext.message()), HasSubstr("without TLS (--tls-cert, --tls-key) "
                                                          "and tokens (--tokens-file)"));
  EXPECT_THAT(std::string(plaintext.message()), HasSubstr("--insecure"));
  EXPECT_THAT(std::string(CheckTransportPolicy("[::]:1", true, false, false).message()),
              HasSubstr("without tokens (--tokens-file);"));
  EXPECT_THAT(std::string(CheckTransportPolicy("10.1.2.3:1", false, true, false).message()),
              HasSubstr("without TLS (--tls-cert, --tls-key);"));
}

TEST(TransportPolicyTest, DescribesTheTransport) {
  EXPECT_EQ(DescribeTransport("127.0.0.1:1", {}, false),
            "plaintext (no TLS), loopback only, no authentication");
  TlsFiles mutual{"c.pem", "k.pem", "ca.pem"};
  EXPECT_EQ(DescribeTransport("0.0.0.0:1", mutual, true),
            "mutual TLS (client certificates required), network-facing, token authentication on");
}

class TlsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    certs_ = new testing::TempDir();
    testing::MakeTestCerts(certs_->path());
  }
  static void TearDownTestSuite() {
    delete certs_;
    certs_ = nullptr;
  }

  static std::string Cert(const std::string& name) { return (certs_->path() / name).string(); }
  static std::string Pem(const std::string& name) { return testing::ReadFileOrFail(Cert(name)); }

  static TlsFiles ServerFiles(bool mutual) {
    return {Cert("server.pem"), Cert("server.key"), mutual ? Cert("ca.pem") : ""};
  }

  std::shared_ptr<grpc::Channel> TlsChannel(int port, const std::string& ca,
                                            const std::string& client = "") {
    grpc::SslCredentialsOptions options;
    options.pem_root_certs = Pem(ca);
    if (!client.empty()) {
      options.pem_cert_chain = Pem(client + ".pem");
      options.pem_private_key = Pem(client + ".key");
    }
    return grpc::CreateChannel(absl::StrCat("localhost:", port), grpc::SslCredentials(options));
  }

  // ListClips with a 5 s deadline.
  static grpc::Status List(const std::shared_ptr<grpc::Channel>& channel,
                           const std::string& token = "") {
    auto stub = v1::IngestService::NewStub(channel);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    if (!token.empty()) context.AddMetadata("authorization", absl::StrCat("Bearer ", token));
    v1::ListClipsResponse response;
    return stub->ListClips(&context, {}, &response);
  }

  static testing::TempDir* certs_;
  testing::TempDir dir_;
};

testing::TempDir* TlsTest::certs_ = nullptr;

TEST_F(TlsTest, CredentialErrorsNameTheFlagAndFile) {
  auto status = MakeServerCredentials({Cert("server.pem"), "", ""}).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("--tls-cert and --tls-key"));

  status = MakeServerCredentials({"", "", Cert("ca.pem")}).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("--tls-client-ca needs"));

  status = MakeServerCredentials({Cert("absent.pem"), Cert("server.key"), ""}).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(status.message()), HasSubstr("--tls-cert " + Cert("absent.pem")));

  // A key where the certificate belongs, and a certificate where the key belongs.
  status = MakeServerCredentials({Cert("server.key"), Cert("server.key"), ""}).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("--tls-cert"));
  status = MakeServerCredentials({Cert("server.pem"), Cert("server.pem"), ""}).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("--tls-key"));
}

TEST_F(TlsTest, ServesTlsClientsTrustingTheCaOnly) {
  SecurityOptions security;
  security.tls = ServerFiles(/*mutual=*/false);
  testing::SecuredServer server((dir_.path() / "db").string(), security);
  ASSERT_TRUE(server.started());

  grpc::Status status = List(TlsChannel(server.port(), "ca.pem"));
  EXPECT_TRUE(status.ok()) << status.error_message();

  // A client that does not trust the server's CA, and a plaintext client, get nothing.
  status = List(TlsChannel(server.port(), "other-ca.pem"));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  status = List(grpc::CreateChannel(absl::StrCat("127.0.0.1:", server.port()),
                                    grpc::InsecureChannelCredentials()));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
}

TEST_F(TlsTest, MutualTlsRequiresAClientCertificateFromTheClientCa) {
  SecurityOptions security;
  security.tls = ServerFiles(/*mutual=*/true);
  testing::SecuredServer server((dir_.path() / "db").string(), security);
  ASSERT_TRUE(server.started());

  grpc::Status status = List(TlsChannel(server.port(), "ca.pem", "client"));
  EXPECT_TRUE(status.ok()) << status.error_message();

  status = List(TlsChannel(server.port(), "ca.pem"));  // no client certificate
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  status = List(TlsChannel(server.port(), "ca.pem", "other-client"));  // signed by another CA
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
}

TEST_F(TlsTest, TokensWorkOverTls) {
  const auto tokens = dir_.path() / "tokens";
  testing::WriteFileOrFail(tokens, absl::StrCat(kToken, " write\n"), 0600);
  SecurityOptions security;
  security.tls = ServerFiles(/*mutual=*/false);
  security.tokens_file = tokens.string();
  testing::SecuredServer server((dir_.path() / "db").string(), security);
  ASSERT_TRUE(server.started());

  const auto channel = TlsChannel(server.port(), "ca.pem");
  EXPECT_EQ(List(channel).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  const grpc::Status status = List(channel, kToken);
  EXPECT_TRUE(status.ok()) << status.error_message();
  bool serving = false;
  EXPECT_TRUE(testing::HealthCheck(channel, &serving).ok());
  EXPECT_TRUE(serving);
}

// The client side (client/channel_credentials.h): a channel made from a CA file, a client
// certificate and a token reaches a mutual-TLS server with tokens without per-call code.
TEST_F(TlsTest, ClientChannelSecurityCarriesCertificatesAndToken) {
  const auto tokens = dir_.path() / "tokens";
  testing::WriteFileOrFail(tokens, absl::StrCat(kToken, " write\n"), 0600);
  SecurityOptions security;
  security.tls = ServerFiles(/*mutual=*/true);
  security.tokens_file = tokens.string();
  testing::SecuredServer server((dir_.path() / "db").string(), security);
  ASSERT_TRUE(server.started());

  const auto channel_for = [&](const client::ChannelSecurityOptions& options) {
    auto made = client::MakeChannelSecurity(options);
    EXPECT_TRUE(made.ok()) << made.status();
    return grpc::experimental::CreateCustomChannelWithInterceptors(
        absl::StrCat("localhost:", server.port()), made->credentials, grpc::ChannelArguments(),
        std::move(made->interceptors));
  };
  grpc::Status status =
      List(channel_for({kToken, Cert("ca.pem"), Cert("client.pem"), Cert("client.key")}));
  EXPECT_TRUE(status.ok()) << status.error_message();
  status = List(channel_for({"", Cert("ca.pem"), Cert("client.pem"), Cert("client.key")}));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << status.error_message();
  status = List(channel_for({kToken, Cert("ca.pem"), "", ""}));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
}

TEST_F(TlsTest, ClientChannelSecurityRejectsInconsistentOptions) {
  auto made = client::MakeChannelSecurity({"", Cert("ca.pem"), Cert("client.pem"), ""});
  EXPECT_EQ(made.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(made.status().message()), HasSubstr("--cert and --key"));
  made = client::MakeChannelSecurity({"", "", Cert("client.pem"), Cert("client.key")});
  EXPECT_EQ(made.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(made.status().message()), HasSubstr("need --ca-file"));
  made = client::MakeChannelSecurity({"", Cert("absent.pem"), "", ""});
  EXPECT_EQ(made.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(made.status().message()), HasSubstr("--ca-file " + Cert("absent.pem")));
  made = client::MakeChannelSecurity({"two words", "", "", ""});
  EXPECT_EQ(made.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(made.status().message()), HasSubstr("--token"));
}

TEST(ServerSecurityTest, RefusesAPublicPlaintextAddressWithoutInsecure) {
  const auto refused = ServerSecurity::Create("0.0.0.0:50051", {});
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);

  SecurityOptions insecure;
  insecure.insecure = true;
  const auto allowed = ServerSecurity::Create("0.0.0.0:50051", insecure);
  ASSERT_TRUE(allowed.ok()) << allowed.status();
  EXPECT_EQ((*allowed)->description(), "plaintext (no TLS), network-facing, no authentication");
  ASSERT_EQ((*allowed)->warnings().size(), 1u);
  EXPECT_THAT((*allowed)->warnings()[0],
              HasSubstr("--insecure: serving 0.0.0.0:50051 without TLS and tokens: "));
}

}  // namespace
}  // namespace motionq::server
