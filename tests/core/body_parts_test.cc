#include "core/body_parts.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/core/synthetic_motion.h"

namespace motionq {
namespace {

using ::testing::HasSubstr;

TEST(BodyPartsTest, CmuSkeletonSplitsIntoTwentyFourTwentyFourFourteen) {
  const Skeleton skeleton = testing::CmuSkeleton();
  ASSERT_EQ(skeleton.channel_count(), 62);
  absl::StatusOr<BodyPartChannels> parts = ResolveBodyParts(skeleton, CmuBodyPartMap());
  ASSERT_TRUE(parts.ok()) << parts.status();
  EXPECT_EQ(parts->columns[static_cast<int>(BodyPart::kTorso)].size(), 24u);
  EXPECT_EQ(parts->columns[static_cast<int>(BodyPart::kArms)].size(), 24u);
  EXPECT_EQ(parts->columns[static_cast<int>(BodyPart::kLegs)].size(), 14u);
  EXPECT_EQ(parts->root_translation_columns.size(), 3u);
  EXPECT_EQ(parts->rotation_columns.size(), 59u);
  // Every channel is placed exactly once.
  std::vector<int> seen(62, 0);
  for (const auto& columns : parts->columns) {
    for (int c : columns) ++seen[c];
  }
  EXPECT_THAT(seen, ::testing::Each(1));
}

TEST(BodyPartsTest, SegmentWithDofsMissingFromTheMapIsAnError) {
  const Skeleton skeleton = testing::CmuSkeleton();
  std::vector<BodyPartMap::Entry> entries = CmuBodyPartMap().entries();
  std::erase_if(entries, [](const BodyPartMap::Entry& e) { return e.segment == "lthumb"; });
  absl::StatusOr<BodyPartMap> map = BodyPartMap::Create(entries);
  ASSERT_TRUE(map.ok());
  absl::StatusOr<BodyPartChannels> parts = ResolveBodyParts(skeleton, *map);
  EXPECT_EQ(parts.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(parts.status().message(), HasSubstr("lthumb"));
}

TEST(BodyPartsTest, IgnoredSegmentsAreSkipped) {
  const Skeleton skeleton = testing::CmuSkeleton();
  std::vector<BodyPartMap::Entry> entries = CmuBodyPartMap().entries();
  for (BodyPartMap::Entry& e : entries) {
    if (e.segment == "lfingers" || e.segment == "rfingers") e.part = BodyPart::kIgnored;
  }
  absl::StatusOr<BodyPartChannels> parts =
      ResolveBodyParts(skeleton, *BodyPartMap::Create(entries));
  ASSERT_TRUE(parts.ok()) << parts.status();
  EXPECT_EQ(parts->columns[static_cast<int>(BodyPart::kArms)].size(), 22u);
}

TEST(BodyPartsTest, MapLookupIsCaseInsensitiveAndRejectsDuplicates) {
  EXPECT_EQ(CmuBodyPartMap().Find("LFemur"), BodyPart::kLegs);
  EXPECT_EQ(CmuBodyPartMap().Find("lhipjoint"), std::nullopt);
  EXPECT_FALSE(BodyPartMap::Create({{"head", BodyPart::kTorso}, {"HEAD", BodyPart::kArms}}).ok());
  EXPECT_FALSE(BodyPartMap::Create({{"", BodyPart::kTorso}}).ok());
}

TEST(BodyPartsTest, PartWithoutChannelsIsAnError) {
  const Skeleton skeleton = testing::CmuSkeleton();
  std::vector<BodyPartMap::Entry> entries = CmuBodyPartMap().entries();
  for (BodyPartMap::Entry& e : entries) {
    if (e.part == BodyPart::kLegs) e.part = BodyPart::kIgnored;
  }
  absl::StatusOr<BodyPartChannels> parts =
      ResolveBodyParts(skeleton, *BodyPartMap::Create(entries));
  EXPECT_THAT(parts.status().message(), HasSubstr("legs"));
}

}  // namespace
}  // namespace motionq
