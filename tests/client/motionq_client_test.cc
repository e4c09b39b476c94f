// motionq::client::Client against a real motionq-server: chunked uploads, local file errors,
// retries while the server is not up yet, and deadlines that bound every call.
#include "client/motionq_client.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include "client/channel.h"
#include "tests/client/cli_test_util.h"

namespace motionq::client::testing {
namespace {

Client MakeClient(const std::string& address, ClientOptions options = {}) {
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel =
      CreateChannel({.target = address, .security = {}});
  EXPECT_TRUE(channel.ok()) << channel.status();
  return Client(*channel, options);
}

v1::ClipMetadata Metadata(const std::string& name, const std::string& asf) {
  v1::ClipMetadata metadata;
  metadata.set_name(name);
  metadata.set_asf_text(ReadFileOrFail(TestDataPath(asf)));
  return metadata;
}

TEST(MotionqClientTest, UploadsTheSameClipWhateverTheChunkSize) {
  TempDir dir;
  ServerProcess server(dir.path() / "motionq.db");
  ASSERT_FALSE(server.address().empty());
  const v1::ClipMetadata metadata = Metadata("141_01.amc", "07.asf");

  Client whole = MakeClient(server.address());
  absl::StatusOr<v1::UploadClipResponse> first =
      whole.UploadClip(metadata, TestDataPath("141_01.amc"));
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_TRUE(first->created());
  EXPECT_EQ(first->frame_count(), 74u);

  // 7-byte chunks split every line and number; the server must see the very same bytes.
  for (std::size_t chunk : {std::size_t{7}, std::size_t{4096}, std::size_t{1} << 20}) {
    Client chunked = MakeClient(server.address(), {.chunk_bytes = chunk});
    absl::StatusOr<v1::UploadClipResponse> again =
        chunked.UploadClip(metadata, TestDataPath("141_01.amc"));
    ASSERT_TRUE(again.ok()) << again.status();
    EXPECT_FALSE(again->created()) << "chunk " << chunk;
    EXPECT_EQ(again->clip_id(), first->clip_id());
    EXPECT_EQ(again->histogram().SerializeAsString(), first->histogram().SerializeAsString());
  }

  v1::ExampleMetadata example;
  example.set_asf_text(metadata.asf_text());
  absl::StatusOr<v1::SearchResponse> search =
      MakeClient(server.address(), {.chunk_bytes = 1000})
          .SearchByExample(example, TestDataPath("141_01.amc"));
  ASSERT_TRUE(search.ok()) << search.status();
  ASSERT_GE(search->hits_size(), 1);
  EXPECT_EQ(search->hits(0).clip_id(), first->clip_id());
  EXPECT_EQ(search->hits(0).distance(), 0);
}

TEST(MotionqClientTest, MissingFileFailsLocallyAndStoresNothing) {
  TempDir dir;
  ServerProcess server(dir.path() / "motionq.db");
  Client client = MakeClient(server.address());
  absl::StatusOr<v1::UploadClipResponse> response =
      client.UploadClip(Metadata("x.amc", "07.asf"), (dir.path() / "absent.amc").string());
  EXPECT_TRUE(absl::IsNotFound(response.status())) << response.status();
  EXPECT_NE(response.status().message().find("absent.amc"), absl::string_view::npos);
  absl::StatusOr<v1::GetStatsResponse> stats = client.GetStats();
  ASSERT_TRUE(stats.ok()) << stats.status();
  EXPECT_EQ(stats->clip_count(), 0u);
  EXPECT_TRUE(absl::IsNotFound(client.DeleteClip(42)));
}

TEST(MotionqClientTest, RetriesWhileTheServerIsUnavailableUntilItComesUp) {
  TempDir dir;
  // A socket on the port takes the client's first connection and drops it, so the client has
  // certainly failed once when the server starts there.
  LoopbackListener listener(4);
  ASSERT_GE(listener.fd(), 0);
  const std::string address = listener.address();
  std::unique_ptr<ServerProcess> server;
  std::thread starter([&] {
    pollfd first{listener.fd(), POLLIN, 0};
    if (poll(&first, 1, 30000) == 1) close(accept(listener.fd(), nullptr, nullptr));
    listener.Close();
    server = std::make_unique<ServerProcess>(dir.path() / "motionq.db",
                                             std::vector<std::string>{"--listen", address});
  });
  Client client = MakeClient(address, {.deadline = absl::Seconds(20),
                                       .max_attempts = 100,
                                       .initial_backoff = absl::Milliseconds(50),
                                       .max_backoff = absl::Milliseconds(400)});
  absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> health =
      client.CheckHealth();
  starter.join();
  ASSERT_TRUE(health.ok()) << health.status();
  EXPECT_EQ(*health, grpc::health::v1::HealthCheckResponse::SERVING);

  // Without retries the same situation fails at once.
  Client impatient = MakeClient("127.0.0.1:" + std::to_string(PickFreePort()),
                                {.deadline = absl::Seconds(20), .max_attempts = 1});
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(absl::IsUnavailable(impatient.GetStats().status()));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(MotionqClientTest, TheDeadlineBoundsAllAttemptsTogether) {
  // Accepts TCP connections but never answers.
  LoopbackListener listener;
  ASSERT_GE(listener.fd(), 0);
  Client client =
      MakeClient(listener.address(), {.deadline = absl::Milliseconds(800), .max_attempts = 5});
  const auto start = std::chrono::steady_clock::now();
  const absl::StatusOr<v1::UploadClipResponse> response =
      client.UploadClip(Metadata("07_01.amc", "07.asf"), TestDataPath("07_01.amc"));
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_TRUE(absl::IsDeadlineExceeded(response.status())) << response.status();
  EXPECT_GE(elapsed, std::chrono::milliseconds(700));
  EXPECT_LT(elapsed, std::chrono::milliseconds(2000));
}

std::vector<std::string> FilesIn(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(MotionqClientTest, ExportWritesTheUploadedBytesAndFailuresLeaveTheFileAlone) {
  TempDir dir;
  ServerProcess server(dir.path() / "motionq.db");
  Client client = MakeClient(server.address());
  absl::StatusOr<v1::UploadClipResponse> uploaded =
      client.UploadClip(Metadata("131_07.amc", "131.asf"), TestDataPath("131_07.amc"));
  ASSERT_TRUE(uploaded.ok()) << uploaded.status();

  const std::filesystem::path out_dir = dir.path() / "out";
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path out = out_dir / "clip.amc";
  absl::StatusOr<v1::ExportedClip> header =
      client.ExportClip(uploaded->clip_id(), v1::CLIP_FORMAT_UNSPECIFIED, out.string());
  ASSERT_TRUE(header.ok()) << header.status();
  EXPECT_EQ(ReadFileOrFail(out), ReadFileOrFail(TestDataPath("131_07.amc")));  // CRLF and all
  EXPECT_EQ(header->size_bytes(), std::filesystem::file_size(out));
  EXPECT_EQ(header->clip().name(), "131_07.amc");
  EXPECT_EQ(std::filesystem::status(out).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);

  // A failed export neither touches the file nor leaves a partial one.
  std::ofstream(out, std::ios::trunc) << "what was here";
  absl::StatusOr<v1::ExportedClip> missing =
      client.ExportClip(uploaded->clip_id() + 9, v1::CLIP_FORMAT_UNSPECIFIED, out.string());
  EXPECT_TRUE(absl::IsNotFound(missing.status())) << missing.status();
  EXPECT_EQ(ReadFileOrFail(out), "what was here");
  EXPECT_EQ(FilesIn(out_dir), std::vector<std::string>{"clip.amc"});
  absl::StatusOr<v1::ExportedClip> unwritable = client.ExportClip(
      uploaded->clip_id(), v1::CLIP_FORMAT_UNSPECIFIED, (dir.path() / "no" / "x.amc").string());
  EXPECT_TRUE(absl::IsNotFound(unwritable.status())) << unwritable.status();

  absl::StatusOr<v1::GetSkeletonResponse> skeleton = client.GetSkeleton(uploaded->skeleton_id());
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  EXPECT_EQ(skeleton->asf_text(), ReadFileOrFail(TestDataPath("131.asf")));
}

TEST(MotionqClientTest, BackupWritesADatabaseAServerCanServe) {
  TempDir dir;
  std::int64_t clip_id = 0;
  const std::filesystem::path copy = dir.path() / "backup" / "copy.db";
  std::filesystem::create_directories(copy.parent_path());
  {
    ServerProcess server(dir.path() / "motionq.db");
    Client client = MakeClient(server.address());
    for (const char* name : {"07_01.amc", "07_02.amc"}) {
      absl::StatusOr<v1::UploadClipResponse> uploaded =
          client.UploadClip(Metadata(name, "07.asf"), TestDataPath(name));
      ASSERT_TRUE(uploaded.ok()) << uploaded.status();
      clip_id = uploaded->clip_id();
    }
    absl::StatusOr<v1::BackupHeader> header = client.Backup(copy.string());
    ASSERT_TRUE(header.ok()) << header.status();
    EXPECT_EQ(header->clip_count(), 2u);
    EXPECT_EQ(header->size_bytes(), std::filesystem::file_size(copy));
    EXPECT_EQ(FilesIn(copy.parent_path()), std::vector<std::string>{"copy.db"});
  }
  ServerProcess restored(copy);
  Client client = MakeClient(restored.address());
  absl::StatusOr<v1::GetStatsResponse> stats = client.GetStats();
  ASSERT_TRUE(stats.ok()) << stats.status();
  EXPECT_EQ(stats->clip_count(), 2u);
  const std::filesystem::path exported = dir.path() / "07_02.amc";
  ASSERT_TRUE(client.ExportClip(clip_id, v1::CLIP_FORMAT_AMC, exported.string()).ok());
  EXPECT_EQ(ReadFileOrFail(exported), ReadFileOrFail(TestDataPath("07_02.amc")));
}

}  // namespace
}  // namespace motionq::client::testing
