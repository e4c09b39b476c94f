#include "core/feature_layout.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/bvh_reader.h"
#include "core/rig_mapping.h"
#include "tests/core/acclaim_test_util.h"

namespace motionq {
namespace {

using ::motionq::testing::TestDataPath;
using ::testing::HasSubstr;

FeatureConfig Version(int version) {
  FeatureConfig config;
  config.version = version;
  return config;
}

// A BVH clip without its first frame (cgspeed's rest pose), with its layout.
struct BvhQuery {
  BvhClip clip;
  FeatureLayout layout;
};

BvhQuery ReadCgspeed(const std::string& path) {
  absl::StatusOr<BvhClip> clip = ReadBvhFile(path);
  EXPECT_TRUE(clip.ok()) << clip.status();
  Motion& motion = clip->motion;
  motion.values.erase(motion.values.begin(), motion.values.begin() + motion.channel_count);
  absl::StatusOr<BodyPartMap> map = MapBvhJoints(clip->skeleton);
  EXPECT_TRUE(map.ok()) << map.status();
  absl::StatusOr<FeatureLayout> layout = FeatureLayoutOf(clip->skeleton, *map);
  EXPECT_TRUE(layout.ok()) << layout.status();
  return {*std::move(clip), *std::move(layout)};
}

// Largest |a - b| / |a| over all windows and parts.
double LargestRelativeDifference(const FeatureMatrix& a, const FeatureMatrix& b) {
  EXPECT_EQ(a.rows(), b.rows());
  double largest = 0;
  for (int w = 0; w < std::min(a.rows(), b.rows()); ++w) {
    for (int p = 0; p < 3; ++p) {
      largest = std::max(largest, std::abs(a(w, p) - b(w, p)) / std::abs(a(w, p)));
    }
  }
  return largest;
}

// cgspeed prints 4 decimals; the features are sigma1 of windows of such angles, so they agree to
// about 1e-4 degree over tens of degrees.
constexpr double kCgspeedFeatureTolerance = 1e-5;

TEST(FeatureLayoutTest, CgspeedBvhGivesTheAmcsFeaturesUnderBothVersions) {
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath("bvh/01.asf"));
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  absl::StatusOr<Motion> amc = ReadAmcFile(TestDataPath("bvh/01_01.amc"), *skeleton);
  ASSERT_TRUE(amc.ok()) << amc.status();
  absl::StatusOr<FeatureLayout> asf_layout = FeatureLayoutOf(*skeleton);
  ASSERT_TRUE(asf_layout.ok()) << asf_layout.status();
  const BvhQuery bvh = ReadCgspeed(TestDataPath("bvh/01_01.bvh"));
  ASSERT_TRUE(bvh.layout.cmu.has_value());
  for (int version : {kChannelValueFeatures, kJointRotationFeatures}) {
    absl::StatusOr<FeatureMatrix> from_amc = ExtractFeatures(*amc, *asf_layout, Version(version));
    absl::StatusOr<FeatureMatrix> from_bvh =
        ExtractFeatures(bvh.clip.motion, bvh.layout, Version(version));
    ASSERT_TRUE(from_amc.ok() && from_bvh.ok());
    EXPECT_LT(LargestRelativeDifference(*from_amc, *from_bvh), kCgspeedFeatureTolerance)
        << "version " << version;
  }
  // Version 1 of the plain channel values (no conversion) differs in the arms, whose CMU axes
  // are far from the world's: what the conversion is for.
  FeatureLayout unconverted = bvh.layout;
  unconverted.cmu.reset();
  absl::StatusOr<FeatureMatrix> plain =
      ExtractFeatures(bvh.clip.motion, unconverted, Version(kChannelValueFeatures));
  absl::StatusOr<FeatureMatrix> from_amc =
      ExtractFeatures(*amc, *asf_layout, Version(kChannelValueFeatures));
  EXPECT_GT(LargestRelativeDifference(*from_amc, *plain), 0.05);
}

TEST(FeatureLayoutTest, ConversionReproducesTheAmcChannelValues) {
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath("bvh/01.asf"));
  absl::StatusOr<Motion> amc = ReadAmcFile(TestDataPath("bvh/01_01.amc"), *skeleton);
  ASSERT_TRUE(skeleton.ok() && amc.ok());
  const BvhQuery bvh = ReadCgspeed(TestDataPath("bvh/01_01.bvh"));
  const Motion converted = ChannelValuesOf(bvh.clip.motion, bvh.layout);
  // lhumerus rx ry rz and lradius rx against LeftArm and LeftForeArm's X/Y/Z rotation columns.
  const auto column = [&](const char* joint, BvhChannel channel) {
    const int j = *bvh.clip.skeleton.FindJoint(joint);
    const std::vector<BvhChannel>& channels = bvh.clip.skeleton.joints[j].channels;
    return bvh.clip.skeleton.channel_offset[j] +
           static_cast<int>(std::find(channels.begin(), channels.end(), channel) -
                            channels.begin());
  };
  const int humerus = skeleton->channel_offset[*skeleton->FindSegment("lhumerus")];
  const int radius = skeleton->channel_offset[*skeleton->FindSegment("lradius")];
  for (int f : {0, 60, 119}) {
    const auto amc_value = [&](int c) { return amc->frames()(f, c); };
    const auto bvh_value = [&](int c) { return converted.frames()(f, c); };
    EXPECT_NEAR(bvh_value(column("LeftArm", BvhChannel::kXrotation)), amc_value(humerus), 1e-3);
    EXPECT_NEAR(bvh_value(column("LeftArm", BvhChannel::kYrotation)), amc_value(humerus + 1), 1e-3);
    EXPECT_NEAR(bvh_value(column("LeftArm", BvhChannel::kZrotation)), amc_value(humerus + 2), 1e-3);
    EXPECT_NEAR(bvh_value(column("LeftForeArm", BvhChannel::kXrotation)), amc_value(radius), 1e-3);
    // The radius has rx only: its other columns are 0.
    EXPECT_EQ(bvh_value(column("LeftForeArm", BvhChannel::kZrotation)), 0.0);
  }
}

TEST(FeatureLayoutTest, OnlyCgspeedsJointSetIsACmuRig) {
  const BvhQuery cmu = ReadCgspeed(TestDataPath("bvh/01_01.bvh"));
  EXPECT_TRUE(IsCmuBvhRig(cmu.clip.skeleton));
  BvhSkeleton renamed = cmu.clip.skeleton;
  renamed.joints[*renamed.FindJoint("LThumb")].name = "LeftHandThumb1";
  EXPECT_FALSE(IsCmuBvhRig(renamed));
  BvhSkeleton missing = cmu.clip.skeleton;
  missing.joints[*missing.FindJoint("RThumb")].channels.clear();
  EXPECT_FALSE(IsCmuBvhRig(missing));
}

// A rig turned about the up axis gives version 2 the same features (the heading is split off);
// here every frame's root Yrotation, the first rotation applied in world axes, gains 90 degrees.
TEST(FeatureLayoutTest, Version2DoesNotDependOnTheDirectionFaced) {
  absl::StatusOr<BvhClip> clip = ParseBvh(R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation
  JOINT Spine
  {
    OFFSET 0 3 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftArm
    {
      OFFSET 2 1 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 3 0 0
      }
    }
  }
  JOINT LeftUpLeg
  {
    OFFSET 1 -1 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -8 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.01
0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
)");
  ASSERT_TRUE(clip.ok()) << clip.status();
  Motion& motion = clip->motion;
  motion.values.clear();
  for (int f = 0; f < 240; ++f) {
    const double t = f / 120.0;
    const double row[] = {std::sin(t),
                          0,
                          2 * t,
                          30 * t,
                          5 * std::sin(3 * t),
                          3 * std::cos(2 * t),
                          10 * std::sin(t),
                          4 * t,
                          0,
                          60 * std::sin(4 * t),
                          20 * t,
                          5,
                          40 * std::sin(5 * t),
                          3,
                          2 * t};
    motion.values.insert(motion.values.end(), std::begin(row), std::end(row));
  }
  absl::StatusOr<BodyPartMap> map = MapBvhJoints(clip->skeleton);
  ASSERT_TRUE(map.ok()) << map.status();
  absl::StatusOr<FeatureLayout> layout = FeatureLayoutOf(clip->skeleton, *map);
  ASSERT_TRUE(layout.ok()) << layout.status();
  EXPECT_FALSE(layout->cmu.has_value());
  Motion turned = motion;
  for (int f = 0; f < 240; ++f) turned.values[f * 15 + 3] += 90;
  absl::StatusOr<FeatureMatrix> a = ExtractFeatures(motion, *layout, Version(2));
  absl::StatusOr<FeatureMatrix> b = ExtractFeatures(turned, *layout, Version(2));
  ASSERT_TRUE(a.ok() && b.ok()) << a.status() << b.status();
  EXPECT_LT(LargestRelativeDifference(*a, *b), 1e-9);
}

TEST(FeatureLayoutTest, ErrorsNameWhatIsWrong) {
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath("bvh/01.asf"));
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  absl::StatusOr<FeatureLayout> layout = FeatureLayoutOf(*skeleton);
  ASSERT_TRUE(layout.ok()) << layout.status();
  Motion narrow;
  narrow.channel_count = 61;
  narrow.values.assign(61, 0.0);
  for (int version : {1, 2}) {
    EXPECT_THAT(ExtractFeatures(narrow, *layout, Version(version)).status().message(),
                HasSubstr("motion has 61 channels but the skeleton has 62"));
  }
  Motion bad;
  bad.channel_count = 62;
  bad.values.assign(62 * 3, 0.0);
  bad.values[62 + 7] = std::nan("");
  for (int version : {1, 2}) {
    EXPECT_THAT(ExtractFeatures(bad, *layout, Version(version)).status().message(),
                HasSubstr("motion value at frame 2, channel 7 is not finite"));
  }
  EXPECT_THAT(ExtractFeatures(bad, *layout, Version(3)).status().message(),
              HasSubstr("feature version 3 is not known"));

  // Legs without length leave version 2 without a hip height; version 1 does not need one.
  Skeleton no_legs = *skeleton;
  for (Segment& segment : no_legs.segments) {
    if (CmuBodyPartMap().Find(segment.name) == BodyPart::kLegs ||
        segment.name.ends_with("hipjoint")) {
      segment.length = 0;
    }
  }
  absl::StatusOr<FeatureLayout> odd = FeatureLayoutOf(no_legs);
  ASSERT_TRUE(odd.ok()) << odd.status();
  Motion still;
  still.channel_count = 62;
  still.values.assign(62 * 3, 0.0);
  EXPECT_TRUE(ExtractFeatures(still, *odd, Version(1)).ok());
  EXPECT_THAT(ExtractFeatures(still, *odd, Version(2)).status().message(),
              HasSubstr("has no hip height"));
}

// The shared corpus: 01_01.bvh, as a query by example, finds 01_01.amc first among the 151 CMU
// clips, under the shipped (version 1) codebook and under a version 2 codebook trained on them.
}  // namespace
}  // namespace motionq
