// FindSegments and FindSegmentsByExample end to end: a real server on a loopback port, a real
// SQLite file, recordings made from the CMU clips of tests/data with the AMC writer.
#include <gmock/gmock.h>
#include <grpcpp/client_context.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/amc_reader.h"
#include "core/amc_writer.h"
#include "core/asf_reader.h"
#include "tests/server/server_test_util.h"
#include "tools/motion_corpus.h"

namespace motionq::server::testing {
namespace {

constexpr double kFps = 120;
// Frames of linear blend between two joined clips (0.1 s).
constexpr int kBlendFrames = 12;
constexpr double kTolerance = 0.25;  // seconds

Motion FramesOf(const Motion& motion, double from_seconds, double to_seconds) {
  const int first = static_cast<int>(std::lround(from_seconds * motion.fps));
  const int last =
      std::min(motion.frame_count(), static_cast<int>(std::lround(to_seconds * motion.fps)));
  Motion part = motion;
  part.values.assign(motion.values.begin() + std::size_t(first) * motion.channel_count,
                     motion.values.begin() + std::size_t(last) * motion.channel_count);
  return part;
}

// `motion` played at `rate` times its speed' inverse: `factor` times as long, each frame
// interpolated linearly between its two nearest source frames.
Motion TimeWarped(const Motion& motion, double factor) {
  const int n = motion.frame_count(), channels = motion.channel_count;
  const int frames = static_cast<int>(std::lround(n * factor));
  Motion warped = motion;
  warped.values.resize(std::size_t(frames) * channels);
  for (int k = 0; k < frames; ++k) {
    const double at = std::min<double>(n - 1, k / factor);
    const int below = static_cast<int>(at);
    const int above = std::min(n - 1, below + 1);
    const double t = at - below;
    for (int c = 0; c < channels; ++c) {
      warped.values[std::size_t(k) * channels + c] =
          (1 - t) * motion.values[std::size_t(below) * channels + c] +
          t * motion.values[std::size_t(above) * channels + c];
    }
  }
  return warped;
}

// A recording made of clips one after the other, joined by linear blends.
class Recording {
 public:
  // Appends `motion`; returns the second at which it starts.
  double Append(const Motion& motion) {
    if (motion_.channel_count == 0) {
      motion_ = motion;
      return 0;
    }
    const int channels = motion_.channel_count;
    const std::vector<double> last(motion_.values.end() - channels, motion_.values.end());
    for (int b = 1; b <= kBlendFrames; ++b) {
      const double t = static_cast<double>(b) / (kBlendFrames + 1);
      for (int c = 0; c < channels; ++c) {
        motion_.values.push_back((1 - t) * last[c] + t * motion.values[c]);
      }
    }
    const double start = motion_.frame_count() / motion_.fps;
    motion_.values.insert(motion_.values.end(), motion.values.begin(), motion.values.end());
    return start;
  }
  const Motion& motion() const { return motion_; }

 private:
  Motion motion_;
};

class SegmentSearchTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { spdlog::set_level(spdlog::level::warn); }

  SegmentSearchTest() : server_(TestServerOptions((dir_.path() / "motionq.db").string())) {
    absl::StatusOr<Skeleton> skeleton = ParseAsf(ReadTestData("07.asf"));
    EXPECT_TRUE(skeleton.ok()) << skeleton.status();
    skeleton_ = *std::move(skeleton);
    grpc::ClientContext context;
    v1::RegisterSkeletonRequest request;
    request.set_asf_text(ReadTestData("07.asf"));
    v1::RegisterSkeletonResponse response;
    EXPECT_TRUE(server_.ingest().RegisterSkeleton(&context, request, &response).ok());
    skeleton_id_ = response.skeleton_id();
  }

  // A clip of tests/data (every CMU skeleton shares 07.asf's channel layout).
  Motion Sample(const std::string& name) {
    absl::StatusOr<Motion> motion = ParseAmc(ReadTestData(name), skeleton_);
    EXPECT_TRUE(motion.ok()) << name << ": " << motion.status();
    return *std::move(motion);
  }

  std::int64_t Upload(const std::string& name, const Motion& motion) {
    v1::UploadClipResponse response;
    v1::ClipMetadata metadata = ClipMetadataFor(name, skeleton_id_, "");
    metadata.set_fps(motion.fps);
    const grpc::Status status =
        UploadClip(server_.ingest(), metadata, WriteAmc(motion, skeleton_), &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response.clip_id();
  }

  v1::FindSegmentsResponse FindByExample(const Motion& motion, const v1::SegmentOptions& options) {
    v1::SegmentExampleMetadata metadata;
    metadata.set_skeleton_id(skeleton_id_);
    metadata.set_fps(motion.fps);
    metadata.set_name("example.amc");
    *metadata.mutable_options() = options;
    v1::FindSegmentsResponse response;
    const grpc::Status status =
        FindSegmentsByExample(server_.query(), metadata, WriteAmc(motion, skeleton_), &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response;
  }

  grpc::Status Find(const v1::FindSegmentsRequest& request, v1::FindSegmentsResponse* response) {
    grpc::ClientContext context;
    return server_.query().FindSegments(&context, request, response);
  }

  TempDir dir_;
  TestServer server_;
  Skeleton skeleton_;
  std::int64_t skeleton_id_ = 0;
};

TEST_F(SegmentSearchTest, FindsAPieceOfOneSourceInALongRecording) {
  Recording recording;
  double piece_start = 0;
  for (const char* name : {"07_01.amc", "09_01.amc", "16_35.amc", "131_07.amc", "07_02.amc",
                           "141_01.amc", "09_01.amc"}) {
    const double start = recording.Append(Sample(name));
    if (std::string(name) == "131_07.amc") piece_start = start;
  }
  const std::int64_t long_id = Upload("session.amc", recording.motion());
  const std::int64_t other_id = Upload("131_07.amc", Sample("131_07.amc"));
  ASSERT_GT(long_id, 0);

  // 1.5-4.5 s of 131_07, recorded again at 60 fps with 0.5 degree noise on every channel.
  std::mt19937_64 random(4);
  const Motion query = tools::AlteredRecording(FramesOf(Sample("131_07.amc"), 1.5, 4.5), skeleton_,
                                               /*step=*/2, /*noise_degrees=*/0.5, random);
  ASSERT_EQ(query.fps, 60);
  v1::SegmentOptions options;
  options.set_top_k(5);
  const v1::FindSegmentsResponse found = FindByExample(query, options);
  ASSERT_GE(found.matches_size(), 2);
  // Found in both clips that hold it, each first in its clip.
  std::map<std::int64_t, v1::SegmentMatch> best;
  for (const v1::SegmentMatch& match : found.matches()) best.emplace(match.clip_id(), match);
  ASSERT_TRUE(best.contains(long_id));
  ASSERT_TRUE(best.contains(other_id));
  const v1::SegmentMatch& in_session = best[long_id];
  EXPECT_EQ(in_session.name(), "session.amc");
  EXPECT_NEAR(in_session.start_seconds(), piece_start + 1.5, kTolerance);
  EXPECT_NEAR(in_session.end_seconds(), piece_start + 4.5, kTolerance);
  EXPECT_EQ(in_session.start_frame(), std::lround(in_session.start_seconds() * kFps));
  EXPECT_EQ(in_session.end_frame() + 1, std::lround(in_session.end_seconds() * kFps));
  EXPECT_NEAR(best[other_id].start_seconds(), 1.5, kTolerance);
  EXPECT_NEAR(best[other_id].end_seconds(), 4.5, kTolerance);
  EXPECT_NEAR(found.query_seconds(), 3.0, kTolerance);
}

TEST_F(SegmentSearchTest, CountsFiveTimeWarpedRepetitionsInOneClip) {
  const Motion source = Sample("131_07.amc");
  const std::int64_t source_id = Upload("131_07.amc", source);
  const Motion segment = FramesOf(source, 1.0, 3.0);
  Recording recording;
  struct Truth {
    double start, end;
  };
  std::vector<Truth> truth;
  const char* between[] = {"07_01.amc",  "09_01.amc", "16_35.amc",
                           "141_01.amc", "07_02.amc", "09_01.amc"};
  const double factors[] = {0.8, 1.25, 1.0, 0.9, 1.15};
  recording.Append(Sample(between[0]));
  for (int copy = 0; copy < 5; ++copy) {
    const Motion warped = TimeWarped(segment, factors[copy]);
    const double start = recording.Append(warped);
    truth.push_back({start, start + warped.duration_seconds()});
    recording.Append(Sample(between[copy + 1]));
  }
  const std::int64_t session_id = Upload("exercises.amc", recording.motion());

  v1::FindSegmentsRequest request;
  request.set_clip_id(source_id);
  request.set_from_seconds(1.0);
  request.set_to_seconds(3.0);
  request.mutable_options()->set_within_clip_id(session_id);
  request.mutable_options()->set_top_k(10);
  v1::FindSegmentsResponse found;
  ASSERT_TRUE(Find(request, &found).ok());
  ASSERT_GE(found.matches_size(), 5);
  for (const v1::SegmentMatch& match : found.matches()) EXPECT_EQ(match.clip_id(), session_id);
  // The five closest are the five copies.
  std::vector<v1::SegmentMatch> five(found.matches().begin(), found.matches().begin() + 5);
  std::sort(five.begin(), five.end(),
            [](const auto& a, const auto& b) { return a.start_seconds() < b.start_seconds(); });
  for (int copy = 0; copy < 5; ++copy) {
    SCOPED_TRACE(copy);
    EXPECT_NEAR(five[copy].start_seconds(), truth[copy].start, kTolerance);
    EXPECT_NEAR(five[copy].end_seconds(), truth[copy].end, kTolerance);
  }
  // Anything else is much farther: a threshold between the two counts exactly five.
  const double fifth = found.matches(4).distance();
  if (found.matches_size() > 5) {
    const double sixth = found.matches(5).distance();
    EXPECT_GT(sixth, 1.5 * fifth) << "fifth " << fifth << ", sixth " << sixth;
    request.mutable_options()->set_max_distance((fifth + sixth) / 2);
    ASSERT_TRUE(Find(request, &found).ok());
    EXPECT_EQ(found.matches_size(), 5);
  }
  // Without a threshold, the cut at the first jump in distance counts exactly the five.
  request.mutable_options()->clear_max_distance();
  request.mutable_options()->set_cut_at_distance_jump(true);
  ASSERT_TRUE(Find(request, &found).ok());
  EXPECT_EQ(found.matches_size(), 5);
}

TEST_F(SegmentSearchTest, BadRangesAndOptionsAreInvalidArgumentsNamingThem) {
  const std::int64_t id = Upload("07_01.amc", Sample("07_01.amc"));  // 316 frames: 2.63 s
  const auto error = [&](std::optional<double> from, std::optional<double> to) {
    v1::FindSegmentsRequest request;
    request.set_clip_id(id);
    if (from) request.set_from_seconds(*from);
    if (to) request.set_to_seconds(*to);
    v1::FindSegmentsResponse response;
    const grpc::Status status = Find(request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    return status.error_message();
  };
  EXPECT_THAT(error(2.0, 1.0), ::testing::HasSubstr("to_seconds (1 s) must be after from_seconds"));
  EXPECT_THAT(error(-0.5, 1.0), ::testing::HasSubstr("from_seconds must be at least 0 s"));
  EXPECT_THAT(error(1.0, 9.0), ::testing::HasSubstr("to_seconds (9 s) is past the clip's end"));
  EXPECT_THAT(error(3.0, std::nullopt), ::testing::HasSubstr("from_seconds (3 s) is past"));
  EXPECT_THAT(error(1.0, 1.1), ::testing::HasSubstr("holds no whole window"));

  v1::FindSegmentsRequest request;
  request.set_clip_id(id);
  request.mutable_options()->set_max_length(0.5);
  v1::FindSegmentsResponse response;
  grpc::Status status = Find(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), ::testing::HasSubstr("max_length"));
  request.mutable_options()->set_max_length(0);
  request.mutable_options()->set_max_distance(-1);
  status = Find(request, &response);
  EXPECT_THAT(status.error_message(), ::testing::HasSubstr("max_distance"));

  request.Clear();
  request.set_clip_id(id + 100);
  EXPECT_EQ(Find(request, &response).error_code(), grpc::StatusCode::NOT_FOUND);

  // The whole clip against itself: found first, whole, at distance 0.
  request.set_clip_id(id);
  ASSERT_TRUE(Find(request, &response).ok());
  ASSERT_GE(response.matches_size(), 1);
  EXPECT_EQ(response.matches(0).clip_id(), id);
  EXPECT_EQ(response.matches(0).distance(), 0);
  EXPECT_EQ(response.matches(0).start_frame(), 0);
}

}  // namespace
}  // namespace motionq::server::testing
