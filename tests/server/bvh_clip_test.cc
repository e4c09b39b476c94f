// BVH clips through the API, end to end: a real server on loopback over a real database file;
// cgspeed's BVH of CMU trial 01_01 and that trial's AMC (tests/data/bvh).
#include <grpcpp/client_context.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <string>
#include <vector>

#include "absl/strings/str_replace.h"
#include "core/bvh_reader.h"
#include "gmock/gmock.h"
#include "tests/server/server_test_util.h"

namespace motionq::server::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

v1::ClipMetadata BvhMetadata(const std::string& name) {
  v1::ClipMetadata metadata;
  metadata.set_name(name);
  metadata.set_format(v1::CLIP_FORMAT_BVH);
  metadata.set_label("walk");
  return metadata;
}

class BvhClipTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { spdlog::set_level(spdlog::level::warn); }

  explicit BvhClipTest(std::size_t max_upload_bytes = std::size_t{64} << 20)
      : server_([&] {
          ServerOptions options = TestServerOptions((dir_.path() / "motionq.db").string());
          options.engine.max_upload_bytes = max_upload_bytes;
          return options;
        }()) {}

  v1::UploadClipResponse UploadBvh(const std::string& name, const std::string& bvh) {
    v1::UploadClipResponse response;
    const grpc::Status status = UploadClip(server_.ingest(), BvhMetadata(name), bvh, &response,
                                           /*chunk_bytes=*/4099);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response;
  }

  // The AMC clips of tests/data and the AMC of trial 01_01 (as "01_01.amc").
  void UploadAmcClips() {
    std::vector<std::pair<std::string, std::string>> clips = {{"01_01.amc", "01.asf"}};
    for (const SampleClip& sample : kSampleClips) clips.emplace_back(sample.amc, sample.asf);
    for (const auto& [amc, asf] : clips) {
      v1::ClipMetadata metadata;
      metadata.set_name(amc);
      const bool trial_01 = amc == "01_01.amc";
      metadata.set_asf_text(ReadTestData(trial_01 ? "bvh/01.asf" : asf));
      v1::UploadClipResponse response;
      const grpc::Status status = UploadClip(
          server_.ingest(), metadata, ReadTestData(trial_01 ? "bvh/01_01.amc" : amc), &response);
      ASSERT_TRUE(status.ok()) << amc << ": " << status.error_message();
    }
  }

  TempDir dir_;
  TestServer server_;
  const std::string bvh_ = ReadTestData("bvh/01_01.bvh");
};

TEST_F(BvhClipTest, UploadStoresTheClipWithItsSkeletonOnce) {
  const v1::UploadClipResponse first = UploadBvh("01_01.bvh", bvh_);
  EXPECT_TRUE(first.created());
  EXPECT_EQ(first.frame_count(), 121u);
  EXPECT_DOUBLE_EQ(first.fps(), 120);
  EXPECT_GT(first.symbols_size(), 0);

  grpc::ClientContext context;
  v1::GetClipRequest get;
  get.set_clip_id(first.clip_id());
  v1::GetClipResponse clip;
  ASSERT_TRUE(server_.ingest().GetClip(&context, get, &clip).ok());
  EXPECT_EQ(clip.clip().format(), v1::CLIP_FORMAT_BVH);
  EXPECT_EQ(clip.clip().frame_count(), 121u);
  EXPECT_DOUBLE_EQ(clip.clip().fps(), 120);
  EXPECT_EQ(clip.clip().label(), "walk");

  // The skeleton is the file's hierarchy, stored as a skeleton and readable as BVH again.
  grpc::ClientContext skeleton_context;
  v1::GetSkeletonRequest skeleton_request;
  skeleton_request.set_skeleton_id(first.skeleton_id());
  v1::GetSkeletonResponse skeleton;
  ASSERT_TRUE(server_.ingest().GetSkeleton(&skeleton_context, skeleton_request, &skeleton).ok());
  EXPECT_EQ(skeleton.format(), v1::CLIP_FORMAT_BVH);
  EXPECT_EQ(skeleton.name(), "Hips");
  EXPECT_THAT(skeleton.asf_text(), StartsWith("HIERARCHY\n"));
  absl::StatusOr<BvhSkeleton> hierarchy = ParseBvhHierarchy(skeleton.asf_text());
  ASSERT_TRUE(hierarchy.ok()) << hierarchy.status();
  absl::StatusOr<BvhClip> file = ParseBvh(bvh_);
  ASSERT_TRUE(file.ok()) << file.status();
  ASSERT_EQ(hierarchy->joints.size(), file->skeleton.joints.size());
  for (std::size_t j = 0; j < hierarchy->joints.size(); ++j) {
    EXPECT_EQ(hierarchy->joints[j].name, file->skeleton.joints[j].name);
    EXPECT_EQ(hierarchy->joints[j].offset, file->skeleton.joints[j].offset);
    EXPECT_EQ(hierarchy->joints[j].channels, file->skeleton.joints[j].channels);
  }

  // The same bytes again: the same clip. Other bytes of the same rig: the same skeleton.
  const v1::UploadClipResponse again = UploadBvh("01_01.bvh", bvh_);
  EXPECT_FALSE(again.created());
  EXPECT_EQ(again.clip_id(), first.clip_id());
  const std::string crlf = absl::StrReplaceAll(bvh_, {{"\n", "\r\n"}});
  const v1::UploadClipResponse other = UploadBvh("01_01 crlf.bvh", crlf);
  EXPECT_TRUE(other.created());
  EXPECT_EQ(other.skeleton_id(), first.skeleton_id());
  EXPECT_EQ(server_.ClipCount(), 2u);

  grpc::ClientContext list_context;
  v1::ListClipsResponse listing;
  ASSERT_TRUE(server_.ingest().ListClips(&list_context, v1::ListClipsRequest(), &listing).ok());
  ASSERT_EQ(listing.clips_size(), 2);
  for (const v1::ClipSummary& listed : listing.clips()) {
    EXPECT_EQ(listed.format(), v1::CLIP_FORMAT_BVH);
  }
}

TEST_F(BvhClipTest, AmcClipsReportTheirFormat) {
  UploadAmcClips();
  grpc::ClientContext context;
  v1::ListClipsResponse listing;
  ASSERT_TRUE(server_.ingest().ListClips(&context, v1::ListClipsRequest(), &listing).ok());
  ASSERT_EQ(listing.clips_size(), 1 + static_cast<int>(std::size(kSampleClips)));
  for (const v1::ClipSummary& clip : listing.clips()) {
    EXPECT_EQ(clip.format(), v1::CLIP_FORMAT_AMC) << clip.name();
  }
}

TEST_F(BvhClipTest, MalformedBvhIsRejectedWithItsLineAndNothingIsStored) {
  const v1::UploadClipResponse stored = UploadBvh("01_01.bvh", bvh_);
  struct Case {
    std::string bvh;
    std::string message;
  };
  const std::string header_end = "Frame Time: .0083333\n";
  ASSERT_NE(bvh_.find(header_end), std::string::npos);
  std::string short_row = bvh_;
  short_row.insert(short_row.find(header_end) + header_end.size(), "1 2 3\n");
  const Case cases[] = {
      {absl::StrReplaceAll(bvh_, {{"CHANNELS 6 Xposition", "CHANNELS 7 Xposition"}}), "bad.bvh:5:"},
      {bvh_.substr(0, bvh_.size() / 2), "bad.bvh:"},
      {short_row, "bad.bvh:"},
      {"HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0\n", "bad.bvh:4:"},
  };
  for (const Case& bad : cases) {
    v1::UploadClipResponse response;
    const grpc::Status status =
        UploadClip(server_.ingest(), BvhMetadata("bad.bvh"), bad.bvh, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(bad.message));
  }
  EXPECT_EQ(server_.ClipCount(), 1u);
  // The stored clip is untouched: its bytes come back as they were.
  grpc::ClientContext context;
  v1::ExportClipRequest request;
  request.set_clip_id(stored.clip_id());
  auto reader = server_.ingest().ExportClip(&context, request);
  v1::ExportClipResponse message;
  std::string bytes;
  while (reader->Read(&message)) {
    if (message.has_header()) {
      EXPECT_EQ(message.header().format(), v1::CLIP_FORMAT_BVH);
    }
    bytes += message.chunk();
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(bytes, bvh_);
}

TEST_F(BvhClipTest, AnUnmappableRigIsRejectedNamingItsJoints) {
  v1::UploadClipResponse response;
  const grpc::Status status = UploadClip(server_.ingest(), BvhMetadata("sinusoidal.bvh"),
                                         ReadTestData("bvh/sinusoidal.bvh"), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("sinusoidal.bvh"));
  EXPECT_THAT(status.error_message(), HasSubstr("child1"));
  EXPECT_EQ(server_.ClipCount(), 0u);
}

TEST_F(BvhClipTest, MetadataThatContradictsTheFileIsRejected) {
  const v1::UploadClipResponse stored = UploadBvh("01_01.bvh", bvh_);
  v1::ClipMetadata with_skeleton = BvhMetadata("a.bvh");
  with_skeleton.set_asf_text(ReadTestData("bvh/01.asf"));
  v1::ClipMetadata with_fps = BvhMetadata("b.bvh");
  with_fps.set_fps(60);
  // An AMC clip cannot follow a BVH clip's skeleton.
  v1::ClipMetadata amc_of_bvh_skeleton;
  amc_of_bvh_skeleton.set_name("c.amc");
  amc_of_bvh_skeleton.set_skeleton_id(stored.skeleton_id());
  const std::pair<v1::ClipMetadata, std::string> cases[] = {
      {with_skeleton, "holds its own skeleton"},
      {with_fps, "Frame Time"},
      {amc_of_bvh_skeleton, "BVH clip's skeleton"},
  };
  for (const auto& [metadata, message] : cases) {
    v1::UploadClipResponse response;
    const grpc::Status status = UploadClip(server_.ingest(), metadata, bvh_, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << metadata.name();
    EXPECT_THAT(status.error_message(), HasSubstr(message));
  }
  EXPECT_EQ(server_.ClipCount(), 1u);
}

TEST_F(BvhClipTest, ABvhClipCannotBeExportedAsAmc) {
  const v1::UploadClipResponse stored = UploadBvh("01_01.bvh", bvh_);
  grpc::ClientContext context;
  v1::ExportClipRequest request;
  request.set_clip_id(stored.clip_id());
  request.set_format(v1::CLIP_FORMAT_AMC);
  auto reader = server_.ingest().ExportClip(&context, request);
  v1::ExportClipResponse message;
  EXPECT_FALSE(reader->Read(&message));
  const grpc::Status status = reader->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("BVH clip and cannot be exported as AMC"));
}

// The export stream's header and bytes.
std::pair<v1::ExportedClip, std::string> Export(TestServer& server, std::int64_t clip_id,
                                                v1::ClipFormat format) {
  grpc::ClientContext context;
  v1::ExportClipRequest request;
  request.set_clip_id(clip_id);
  request.set_format(format);
  auto reader = server.ingest().ExportClip(&context, request);
  v1::ExportClipResponse message;
  v1::ExportedClip header;
  std::string bytes;
  while (reader->Read(&message)) {
    if (message.has_header()) {
      header = message.header();
    } else {
      bytes += message.chunk();
    }
  }
  const grpc::Status status = reader->Finish();
  EXPECT_TRUE(status.ok()) << status.error_message();
  return {header, bytes};
}

TEST_F(BvhClipTest, AnAmcClipExportedAsBvhIsFoundAsThatClip) {
  UploadAmcClips();
  const auto [header, bvh] = Export(server_, 1, v1::CLIP_FORMAT_BVH);  // 01_01.amc
  EXPECT_EQ(header.format(), v1::CLIP_FORMAT_BVH);
  EXPECT_EQ(header.size_bytes(), bvh.size());
  absl::StatusOr<BvhClip> read = ParseBvh(bvh);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->motion.frame_count(), 120);
  EXPECT_EQ(read->skeleton.joints.front().name, "root");
  // As AMC (its own format) it is the uploaded file.
  EXPECT_EQ(Export(server_, 1, v1::CLIP_FORMAT_AMC).second, ReadTestData("bvh/01_01.amc"));

  v1::ExampleMetadata metadata;
  metadata.set_format(v1::CLIP_FORMAT_BVH);
  metadata.mutable_options()->set_top_k(2);
  v1::SearchResponse response;
  const grpc::Status status = SearchByExample(server_.query(), metadata, bvh, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_GT(response.hits_size(), 0);
  EXPECT_EQ(response.hits(0).name(), "01_01.amc");
  EXPECT_LT(response.hits(0).distance(), 1e-6);
}

TEST_F(BvhClipTest, SearchByBvhExampleFindsTheAmcOfTheSameTrialFirst) {
  UploadAmcClips();
  v1::ExampleMetadata metadata;
  metadata.set_format(v1::CLIP_FORMAT_BVH);
  metadata.set_name("01_01.bvh");
  metadata.mutable_options()->set_top_k(3);
  v1::SearchResponse response;
  const grpc::Status status = SearchByExample(server_.query(), metadata, bvh_, &response, 1000);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_GT(response.hits_size(), 0);
  EXPECT_EQ(response.hits(0).name(), "01_01.amc");
  EXPECT_GT(response.query_symbols_size(), 0);
  // Nothing was stored.
  EXPECT_EQ(server_.ClipCount(), 1 + std::size(kSampleClips));
}

class BvhUploadLimitTest : public BvhClipTest {
 protected:
  BvhUploadLimitTest() : BvhClipTest(/*max_upload_bytes=*/50000) {}
};

TEST_F(BvhUploadLimitTest, ABvhOverTheLimitIsResourceExhausted) {
  ASSERT_GT(bvh_.size(), 50000u);
  v1::UploadClipResponse response;
  const grpc::Status status =
      UploadClip(server_.ingest(), BvhMetadata("01_01.bvh"), bvh_, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("50000 bytes"));
  EXPECT_EQ(server_.ClipCount(), 0u);
}

}  // namespace
}  // namespace motionq::server::testing
