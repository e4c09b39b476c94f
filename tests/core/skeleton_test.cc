#include "core/skeleton.h"

#include <gtest/gtest.h>

namespace motionq {
namespace {

TEST(SkeletonTest, DofNamesUseAsfSpelling) {
  EXPECT_EQ(DofName(Dof::kRx), "rx");
  EXPECT_EQ(DofName(Dof::kRy), "ry");
  EXPECT_EQ(DofName(Dof::kRz), "rz");
  EXPECT_EQ(DofName(Dof::kTx), "tx");
  EXPECT_EQ(DofName(Dof::kTy), "ty");
  EXPECT_EQ(DofName(Dof::kTz), "tz");
  EXPECT_EQ(DofName(Dof::kLength), "l");
}

TEST(SkeletonTest, FindSegmentIgnoresCase) {
  Skeleton skeleton;
  skeleton.segments.resize(3);
  skeleton.segments[0].name = "root";
  skeleton.segments[1].name = "lfemur";
  skeleton.segments[2].name = "LTibia";
  EXPECT_EQ(skeleton.FindSegment("root"), 0);
  EXPECT_EQ(skeleton.FindSegment("LFEMUR"), 1);
  EXPECT_EQ(skeleton.FindSegment("ltibia"), 2);
  EXPECT_EQ(skeleton.FindSegment("ltibi"), std::nullopt);
  EXPECT_EQ(skeleton.FindSegment(""), std::nullopt);
}

}  // namespace
}  // namespace motionq
