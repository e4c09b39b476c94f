#include "core/bvh_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/bvh_reader.h"
#include "core/feature_layout.h"
#include "core/kinematics.h"
#include "core/rig_mapping.h"
#include "tests/core/acclaim_test_util.h"

namespace motionq {
namespace {

using ::motionq::testing::ReadTestData;
using ::motionq::testing::TestDataPath;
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

// Joint positions by name, an End Site under its parent's name + " End Site" (an ASF bone's
// tip, "<bone> end", is its End Site).
std::map<std::string, std::vector<Eigen::Vector3d>> PositionsByName(const Rig& rig,
                                                                    const RigMotion& motion) {
  const std::vector<Eigen::Vector3d> positions = JointPositions(rig, motion);
  std::map<std::string, std::vector<Eigen::Vector3d>> by_name;
  for (int j = 0; j < rig.joint_count(); ++j) {
    const RigJoint& joint = rig.joints[j];
    const std::string name = joint.end ? rig.joints[joint.parent].name + " End Site" : joint.name;
    std::vector<Eigen::Vector3d>& track = by_name[name];
    for (int f = 0; f < motion.frame_count; ++f) {
      track.push_back(positions[static_cast<std::size_t>(f) * rig.joint_count() + j]);
    }
  }
  return by_name;
}

struct AcclaimClip {
  Skeleton skeleton;
  Motion motion;
};

AcclaimClip ReadAcclaim(const char* asf, const char* amc) {
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath(asf));
  EXPECT_TRUE(skeleton.ok()) << skeleton.status();
  absl::StatusOr<Motion> motion = ReadAmcFile(TestDataPath(amc), *skeleton);
  EXPECT_TRUE(motion.ok()) << motion.status();
  return {*std::move(skeleton), *std::move(motion)};
}

// A written BVH of the AMC, read back.
BvhClip ConvertedAndReadBack(const AcclaimClip& amc) {
  absl::StatusOr<BvhClip> converted = BvhOfAcclaim(amc.skeleton, amc.motion);
  EXPECT_TRUE(converted.ok()) << converted.status();
  absl::StatusOr<std::string> text = WriteBvh(converted->skeleton, converted->motion);
  EXPECT_TRUE(text.ok()) << text.status();
  absl::StatusOr<BvhClip> read = ParseBvh(*text);
  EXPECT_TRUE(read.ok()) << read.status();
  return *std::move(read);
}

TEST(BvhOfAcclaimTest, ForwardKinematicsOfTheBvhGivesTheAmcsJointPositions) {
  for (const auto& [asf, amc] :
       {std::pair{"bvh/01.asf", "bvh/01_01.amc"}, std::pair{"07.asf", "07_01.amc"},
        std::pair{"131.asf", "131_07.amc"}}) {
    const AcclaimClip acclaim = ReadAcclaim(asf, amc);
    const BvhClip bvh = ConvertedAndReadBack(acclaim);
    EXPECT_EQ(bvh.motion.frame_count(), acclaim.motion.frame_count());
    EXPECT_EQ(bvh.motion.fps, acclaim.motion.fps);

    absl::StatusOr<Rig> amc_rig = RigOf(acclaim.skeleton);
    ASSERT_TRUE(amc_rig.ok()) << amc_rig.status();
    absl::StatusOr<RigMotion> amc_pose = PoseOf(acclaim.skeleton, *amc_rig, acclaim.motion);
    ASSERT_TRUE(amc_pose.ok()) << amc_pose.status();
    absl::StatusOr<Rig> bvh_rig = RigOf(bvh.skeleton);
    ASSERT_TRUE(bvh_rig.ok()) << bvh_rig.status();
    absl::StatusOr<RigMotion> bvh_pose = PoseOf(bvh.skeleton, *bvh_rig, bvh.motion);
    ASSERT_TRUE(bvh_pose.ok()) << bvh_pose.status();

    // 1e-6 of the shortest bone of the skeleton.
    double shortest = std::numeric_limits<double>::infinity();
    for (const Segment& segment : acclaim.skeleton.segments) {
      if (segment.length > 0) shortest = std::min(shortest, segment.length);
    }
    const double tolerance = 1e-6 * shortest;
    const auto expected = PositionsByName(*amc_rig, *amc_pose);
    const auto actual = PositionsByName(*bvh_rig, *bvh_pose);
    ASSERT_EQ(actual.size(), expected.size()) << amc;
    double largest = 0;
    for (const auto& [name, track] : expected) {
      ASSERT_TRUE(actual.contains(name)) << amc << ": " << name;
      const std::vector<Eigen::Vector3d>& other = actual.at(name);
      ASSERT_EQ(other.size(), track.size());
      for (std::size_t f = 0; f < track.size(); ++f) {
        largest = std::max(largest, (other[f] - track[f]).norm());
      }
    }
    EXPECT_LE(largest, tolerance) << amc;
  }
}

TEST(BvhOfAcclaimTest, TheBvhOfACmuClipHasTheAmcsFeatures) {
  const AcclaimClip acclaim = ReadAcclaim("07.asf", "07_01.amc");
  const BvhClip bvh = ConvertedAndReadBack(acclaim);
  EXPECT_TRUE(IsCmuBvhRig(bvh.skeleton));
  absl::StatusOr<FeatureLayout> amc_layout = FeatureLayoutOf(acclaim.skeleton);
  ASSERT_TRUE(amc_layout.ok()) << amc_layout.status();
  absl::StatusOr<BodyPartMap> map = MapBvhJoints(bvh.skeleton);
  ASSERT_TRUE(map.ok()) << map.status();
  absl::StatusOr<FeatureLayout> bvh_layout = FeatureLayoutOf(bvh.skeleton, *map);
  ASSERT_TRUE(bvh_layout.ok()) << bvh_layout.status();
  for (int version : {kChannelValueFeatures, kJointRotationFeatures}) {
    FeatureConfig config;
    config.version = version;
    absl::StatusOr<FeatureMatrix> expected = ExtractFeatures(acclaim.motion, *amc_layout, config);
    ASSERT_TRUE(expected.ok()) << expected.status();
    absl::StatusOr<FeatureMatrix> actual = ExtractFeatures(bvh.motion, *bvh_layout, config);
    ASSERT_TRUE(actual.ok()) << actual.status();
    ASSERT_EQ(actual->rows(), expected->rows());
    EXPECT_LE((*actual - *expected).cwiseAbs().maxCoeff(), 1e-9 * expected->cwiseAbs().maxCoeff())
        << "feature version " << version;
  }
}

}  // namespace
}  // namespace motionq
