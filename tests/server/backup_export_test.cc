// Getting stored data back and online backup, end to end: a real server on loopback over a
// real database file, real CMU clips from tests/data.
#include <grpcpp/client_context.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "storage/motion_store.h"
#include "tests/server/server_test_util.h"

namespace motionq::server::testing {
namespace {

using ::testing::HasSubstr;

v1::ClipMetadata InlineMetadata(const std::string& name, const SampleClip& sample) {
  v1::ClipMetadata metadata;
  metadata.set_name(name);
  metadata.set_asf_text(ReadTestData(sample.asf));
  metadata.set_label(sample.label);
  metadata.set_subject("subject-" + name);
  metadata.set_fps(120);
  v1::Tag* tag = metadata.add_tags();
  tag->set_key("source");
  tag->set_value("tests/data");
  return metadata;
}

std::int64_t Upload(TestServer& server, const std::string& name, const SampleClip& sample) {
  v1::UploadClipResponse response;
  const grpc::Status status = UploadClip(server.ingest(), InlineMetadata(name, sample),
                                         ReadTestData(sample.amc), &response);
  EXPECT_TRUE(status.ok()) << name << ": " << status.error_message();
  return response.clip_id();
}

class BackupExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { spdlog::set_level(spdlog::level::warn); }

  BackupExportTest() : server_(TestServerOptions((dir_.path() / "motionq.db").string())) {}

  TempDir dir_;
  TestServer server_;
};

TEST_F(BackupExportTest, ExportReturnsExactlyTheUploadedBytes) {
  for (const SampleClip& sample : kSampleClips) {
    SCOPED_TRACE(sample.amc);
    const std::int64_t id = Upload(server_, sample.amc, sample);
    const std::string original = ReadTestData(sample.amc);
    for (v1::ClipFormat format : {v1::CLIP_FORMAT_UNSPECIFIED, v1::CLIP_FORMAT_AMC}) {
      v1::ExportClipRequest request;
      request.set_clip_id(id);
      request.set_format(format);
      v1::ExportedClip header;
      std::string bytes;
      int chunks = 0;
      const grpc::Status status = ExportClip(server_.ingest(), request, &header, &bytes, &chunks);
      ASSERT_TRUE(status.ok()) << status.error_message();
      EXPECT_EQ(bytes, original);
      EXPECT_EQ(Sha256Hex(bytes), Sha256Hex(original));
      EXPECT_EQ(header.sha256(), Sha256Hex(original));
      EXPECT_EQ(header.size_bytes(), original.size());
      EXPECT_EQ(header.format(), v1::CLIP_FORMAT_AMC);
      EXPECT_EQ(header.clip().clip_id(), id);
      EXPECT_EQ(header.clip().name(), sample.amc);
      EXPECT_EQ(header.clip().label(), sample.label);
      EXPECT_EQ(header.clip().subject(), std::string("subject-") + sample.amc);
      ASSERT_EQ(header.clip().tags_size(), 1);
      EXPECT_EQ(header.clip().tags(0).value(), "tests/data");
      EXPECT_GE(chunks, 1);
    }
  }
}

TEST_F(BackupExportTest, ExportErrorsHaveTheirCodes) {
  const std::int64_t id = Upload(server_, "07_01.amc", kSampleClips[0]);
  v1::ExportClipRequest request;
  v1::ExportedClip header;
  std::string bytes;
  request.set_clip_id(id + 100);
  grpc::Status status = ExportClip(server_.ingest(), request, &header, &bytes);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr(std::to_string(id + 100)));
  request.set_clip_id(id);
  request.set_format(static_cast<v1::ClipFormat>(77));
  status = ExportClip(server_.ingest(), request, &header, &bytes);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("format 77"));
  EXPECT_TRUE(bytes.empty());
}

grpc::Status GetPoses(TestServer& server, std::int64_t clip_id, std::uint32_t count,
                      v1::StickFigures* response) {
  grpc::ClientContext context;
  v1::GetPosesRequest request;
  request.set_clip_id(clip_id);
  request.set_count(count);
  return server.ingest().GetPoses(&context, request, response);
}

TEST(BackupExportRetentionTest, ClipsStoredWithoutTheirBytesCannotBeExportedOrDrawn) {
  spdlog::set_level(spdlog::level::warn);
  TempDir dir;
  ServerOptions options = TestServerOptions((dir.path() / "motionq.db").string());
  options.engine.retain_raw_amc = false;
  TestServer server(options);
  const std::int64_t id = Upload(server, "07_01.amc", kSampleClips[0]);
  v1::ExportClipRequest request;
  request.set_clip_id(id);
  v1::ExportedClip header;
  std::string bytes;
  const grpc::Status status = ExportClip(server.ingest(), request, &header, &bytes);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("--retain-raw"));
  v1::StickFigures poses;
  const grpc::Status no_poses = GetPoses(server, id, 4, &poses);
  EXPECT_EQ(no_poses.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(no_poses.error_message(), HasSubstr("--retain-raw"));
}

TEST_F(BackupExportTest, GetPosesGivesEvenlySpacedFiguresOfTheStoredClip) {
  const std::int64_t id = Upload(server_, "07_01.amc", kSampleClips[0]);
  v1::StickFigures poses;
  const grpc::Status status = GetPoses(server_, id, 5, &poses);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(poses.poses_size(), 5);
  EXPECT_EQ(poses.poses(0).frame(), 0u);
  EXPECT_EQ(poses.poses(4).frame(), 315u);  // 07_01.amc has 316 frames
  EXPECT_DOUBLE_EQ(poses.poses(4).seconds(), 315 / 120.0);
  EXPECT_EQ(poses.up_axis(), 1u);
  EXPECT_FALSE(poses.up_negative());
  std::map<v1::BodyPart, int> parts;
  for (int j = 0; j < poses.joints_size(); ++j) {
    EXPECT_LT(poses.joints(j).parent(), j);
    ++parts[poses.joints(j).part()];
  }
  EXPECT_EQ(poses.joints(0).parent(), -1);
  EXPECT_GT(parts[v1::BODY_PART_TORSO], 0);
  EXPECT_GT(parts[v1::BODY_PART_ARMS], 0);
  EXPECT_GT(parts[v1::BODY_PART_LEGS], 0);
  EXPECT_EQ(parts[v1::BODY_PART_UNSPECIFIED], 0);
  for (const v1::Pose& pose : poses.poses()) {
    EXPECT_EQ(pose.positions_size(), 3 * poses.joints_size());
  }
  // The walk moves: the root is elsewhere at the end.
  EXPECT_NE(poses.poses(0).positions(2), poses.poses(4).positions(2));

  v1::StickFigures defaults;
  ASSERT_TRUE(GetPoses(server_, id, 0, &defaults).ok());
  EXPECT_EQ(defaults.poses_size(), 8);
  v1::StickFigures refused;
  const grpc::Status too_many = GetPoses(server_, id, 65, &refused);
  EXPECT_EQ(too_many.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(too_many.error_message(), HasSubstr("1..64"));
  EXPECT_EQ(GetPoses(server_, id + 100, 4, &refused).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(BackupExportTest, GetSkeletonReturnsTheRegisteredAsfText) {
  const std::int64_t id = Upload(server_, "16_35.amc", kSampleClips[3]);
  grpc::ClientContext get_context;
  v1::GetClipRequest get;
  get.set_clip_id(id);
  v1::GetClipResponse clip;
  ASSERT_TRUE(server_.ingest().GetClip(&get_context, get, &clip).ok());

  grpc::ClientContext context;
  v1::GetSkeletonRequest request;
  request.set_skeleton_id(clip.clip().skeleton_id());
  v1::GetSkeletonResponse skeleton;
  const grpc::Status status = server_.ingest().GetSkeleton(&context, request, &skeleton);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(skeleton.asf_text(), ReadTestData("16.asf"));  // CRLF kept
  EXPECT_EQ(skeleton.skeleton_id(), clip.clip().skeleton_id());
  EXPECT_FALSE(skeleton.name().empty());

  grpc::ClientContext missing_context;
  request.set_skeleton_id(clip.clip().skeleton_id() + 50);
  EXPECT_EQ(server_.ingest().GetSkeleton(&missing_context, request, &skeleton).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(BackupExportTest, BackupDuringUploadsHoldsEveryAcknowledgedClipWhole) {
  // Uploads keep coming from another thread while the backup runs.
  std::mutex mutex;
  std::condition_variable acknowledgement;
  std::map<std::int64_t, std::string> acknowledged;  // id -> sample file
  std::atomic<bool> stop{false};
  std::thread uploader([&] {
    for (int n = 0; !stop; ++n) {
      const SampleClip& sample = kSampleClips[n % std::size(kSampleClips)];
      const std::int64_t id = Upload(server_, "upload-" + std::to_string(n), sample);
      {
        std::lock_guard lock(mutex);
        acknowledged[id] = sample.amc;
      }
      acknowledgement.notify_one();
    }
  });
  const auto acknowledged_count = [&] {
    std::lock_guard lock(mutex);
    return acknowledged.size();
  };
  const auto wait_for_acknowledged = [&](std::size_t count) {
    std::unique_lock lock(mutex);
    return acknowledgement.wait_for(lock, std::chrono::seconds(60),
                                    [&] { return acknowledged.size() >= count; });
  };
  EXPECT_TRUE(wait_for_acknowledged(8));
  std::map<std::int64_t, std::string> before;
  {
    std::lock_guard lock(mutex);
    before = acknowledged;
  }
  v1::BackupHeader header;
  v1::BackupTrailer trailer;
  std::string bytes;
  const grpc::Status status = Backup(server_.admin(), &header, &bytes, &trailer);
  const std::size_t at_end = acknowledged_count();
  EXPECT_TRUE(wait_for_acknowledged(at_end + 2));  // the server kept serving
  stop = true;
  uploader.join();
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(header.size_bytes(), bytes.size());
  EXPECT_EQ(trailer.sha256(), Sha256Hex(bytes));
  EXPECT_GE(header.clip_count(), before.size());
  EXPECT_EQ(header.active_codebook_version(), 1);
  // Nothing of the server's temporary copy is left beside the database.
  for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
    EXPECT_THAT(entry.path().filename().string(), ::testing::StartsWith("motionq.db"));
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr("snapshot")));
  }

  const std::filesystem::path copy = dir_.path() / "restored" / "motionq.db";
  std::filesystem::create_directories(copy.parent_path());
  std::ofstream(copy, std::ios::binary) << bytes;
  {
    auto store = storage::MotionStore::Open(copy.string());
    ASSERT_TRUE(store.ok()) << store.status();
    EXPECT_TRUE((*store)->CheckIntegrity().ok());
  }
  // Restore = serve the copy.
  TestServer restored(TestServerOptions(copy.string()));
  EXPECT_EQ(restored.ClipCount(), header.clip_count());
  for (const auto& [id, file] : before) {
    SCOPED_TRACE(id);
    v1::ExportClipRequest request;
    request.set_clip_id(id);
    v1::ExportedClip exported;
    std::string clip_bytes;
    const grpc::Status exported_status =
        ExportClip(restored.ingest(), request, &exported, &clip_bytes);
    ASSERT_TRUE(exported_status.ok()) << exported_status.error_message();
    EXPECT_EQ(clip_bytes, ReadTestData(file));
    grpc::ClientContext context;
    v1::SearchByIdRequest search;
    search.set_clip_id(id);
    search.mutable_options()->set_include_self(true);
    v1::SearchResponse hits;
    ASSERT_TRUE(restored.query().SearchById(&context, search, &hits).ok());
    ASSERT_GT(hits.hits_size(), 0);
  }
}

}  // namespace
}  // namespace motionq::server::testing
