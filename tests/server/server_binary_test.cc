// The motionq-server binary as an operator runs it: flags, the "listening on" log line, and a
// graceful shutdown on SIGTERM that lets an in-flight upload finish and closes the database.
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>

#include "storage/motion_store.h"
#include "tests/server/server_test_util.h"
#include "tests/testing/subprocess.h"

namespace motionq::server::testing {
namespace {

TEST(ServerBinaryTest, SigtermLetsTheInFlightUploadFinishThenExitsCleanly) {
  TempDir dir;
  const std::string db_path = (dir.path() / "motionq.db").string();
  // At debug level the server says when it admits a clip stream.
  ServerProcess process(db_path, {"--shutdown-grace-seconds", "10", "--log-level", "debug"});
  ASSERT_FALSE(process.address().empty());
  auto channel = grpc::CreateChannel(process.address(), grpc::InsecureChannelCredentials());
  auto ingest = v1::IngestService::NewStub(channel);
  {
    // Connect first, so the upload below is in flight on the server when SIGTERM arrives.
    grpc::ClientContext context;
    v1::ListClipsResponse listing;
    ASSERT_TRUE(ingest->ListClips(&context, v1::ListClipsRequest(), &listing).ok());
  }

  const std::string amc = ReadTestData("07_01.amc");
  grpc::ClientContext context;
  v1::UploadClipResponse response;
  auto writer = ingest->UploadClip(&context, &response);
  v1::UploadClipRequest request;
  request.mutable_metadata()->set_name("07_01.amc");
  request.mutable_metadata()->set_asf_text(ReadTestData("07.asf"));
  request.mutable_metadata()->set_label("walk");
  ASSERT_TRUE(writer->Write(request));
  request.set_amc_chunk(amc.substr(0, amc.size() / 2));
  ASSERT_TRUE(writer->Write(request));
  ASSERT_TRUE(process.WaitForLog("clip stream admitted", std::chrono::seconds(30)))
      << process.log();

  // The rest of the clip goes once the shutdown has begun.
  process.Signal(SIGTERM);
  ASSERT_TRUE(process.WaitForLog("shutting down", std::chrono::seconds(30))) << process.log();
  request.set_amc_chunk(amc.substr(amc.size() / 2));
  EXPECT_TRUE(writer->Write(request));
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.frame_count(), 316u);

  EXPECT_EQ(process.WaitForExit(std::chrono::seconds(15)), 0) << process.log();
  EXPECT_NE(process.log().find("shutting down"), std::string::npos) << process.log();
  EXPECT_NE(process.log().find("method=/motionq.v1.IngestService/UploadClip code=OK"),
            std::string::npos)
      << process.log();
  // Patient fields never reach the log.
  EXPECT_EQ(process.log().find("07_01"), std::string::npos) << process.log();
  EXPECT_EQ(process.log().find("walk"), std::string::npos) << process.log();

  // The acknowledged clip is in the file, which opens cleanly.
  auto store = storage::MotionStore::Open(db_path);
  ASSERT_TRUE(store.ok()) << store.status();
  auto stats = (*store)->GetStats();
  ASSERT_TRUE(stats.ok()) << stats.status();
  EXPECT_EQ(stats->clip_count, 1);
  EXPECT_EQ(stats->active_codebook_version, 1);
}

TEST(ServerBinaryTest, BadFlagsExitWithUsage) {
  const ::motionq::testing::ProcessResult result =
      ::motionq::testing::RunBinary("motionq-server", {"--max-upload-bytes", "zero"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--max-upload-bytes: expected an integer"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("Usage: motionq-server"), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty()) << result.out;
}

}  // namespace
}  // namespace motionq::server::testing
