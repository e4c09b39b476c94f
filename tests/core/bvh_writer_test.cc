#include "core/bvh_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "core/bvh_reader.h"
#include "tests/core/acclaim_test_util.h"

namespace motionq {
namespace {

using ::motionq::testing::ReadTestData;
using ::testing::HasSubstr;
using ::testing::StartsWith;

void ExpectSameSkeleton(const BvhSkeleton& a, const BvhSkeleton& b) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
    EXPECT_EQ(a.joints[j].end_site, b.joints[j].end_site);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset) << a.joints[j].name;
    EXPECT_EQ(a.joints[j].channels, b.joints[j].channels) << a.joints[j].name;
  }
  EXPECT_EQ(a.channel_offset, b.channel_offset);
}

TEST(BvhWriterTest, WrittenClipsReadBackValueForValue) {
  for (const char* file : {"bvh/01_01.bvh", "bvh/sinusoidal.bvh"}) {
    absl::StatusOr<BvhClip> clip = ParseBvh(ReadTestData(file));
    ASSERT_TRUE(clip.ok()) << clip.status();
    absl::StatusOr<std::string> text = WriteBvh(clip->skeleton, clip->motion);
    ASSERT_TRUE(text.ok()) << text.status();
    absl::StatusOr<BvhClip> again = ParseBvh(*text);
    ASSERT_TRUE(again.ok()) << again.status();
    ExpectSameSkeleton(clip->skeleton, again->skeleton);
    EXPECT_EQ(again->motion.values, clip->motion.values) << file;
    EXPECT_EQ(again->motion.fps, clip->motion.fps) << file;

    const std::string hierarchy = WriteBvhHierarchy(clip->skeleton);
    EXPECT_THAT(*text, StartsWith(hierarchy + "MOTION\n"));
    absl::StatusOr<BvhSkeleton> skeleton = ParseBvhHierarchy(hierarchy);
    ASSERT_TRUE(skeleton.ok()) << skeleton.status();
    ExpectSameSkeleton(clip->skeleton, *skeleton);
  }
}

TEST(BvhWriterTest, AMotionThatDoesNotFitIsRejected) {
  absl::StatusOr<BvhClip> clip = ParseBvh(ReadTestData("bvh/sinusoidal.bvh"));
  ASSERT_TRUE(clip.ok()) << clip.status();
  Motion wrong = clip->motion;
  wrong.channel_count += 1;
  EXPECT_THAT(WriteBvh(clip->skeleton, wrong).status().message(), HasSubstr("channels"));
  Motion empty = clip->motion;
  empty.values.clear();
  EXPECT_THAT(WriteBvh(clip->skeleton, empty).status().message(), HasSubstr("no frames"));
  Motion no_rate = clip->motion;
  no_rate.fps = 0;
  EXPECT_THAT(WriteBvh(clip->skeleton, no_rate).status().message(), HasSubstr("fps"));
}

}  // namespace
}  // namespace motionq
