#include "core/stick_figures.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/bvh_reader.h"
#include "core/kinematics.h"
#include "core/rig_mapping.h"
#include "tests/testing/files.h"

namespace motionq {
namespace {

using ::motionq::testing::ReadTestData;

int JointNamed(const StickFigures& figures, const std::string& name) {
  for (std::size_t j = 0; j < figures.joints.size(); ++j) {
    if (figures.joints[j].name == name) return static_cast<int>(j);
  }
  ADD_FAILURE() << "no joint " << name;
  return 0;
}

TEST(EvenlySpacedFramesTest, IncludesBothEndsAndNeverRepeatsAFrame) {
  EXPECT_EQ(EvenlySpacedFrames(101, 5), (std::vector<int>{0, 25, 50, 75, 100}));
  EXPECT_EQ(EvenlySpacedFrames(10, 1), (std::vector<int>{5}));
  EXPECT_EQ(EvenlySpacedFrames(3, 8), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(EvenlySpacedFrames(316, 2), (std::vector<int>{0, 315}));
  EXPECT_TRUE(EvenlySpacedFrames(0, 4).empty());
  EXPECT_TRUE(EvenlySpacedFrames(10, 0).empty());
}

TEST(StickFiguresTest, AsfClipFiguresAreItsJointPositionsWithCmuPartsAndYUp) {
  const absl::StatusOr<Skeleton> skeleton = ParseAsf(ReadTestData("07.asf"));
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  const absl::StatusOr<Motion> motion = ParseAmc(ReadTestData("07_01.amc"), *skeleton);
  ASSERT_TRUE(motion.ok()) << motion.status();
  const std::vector<int> frames = {0, 150, 315};
  const absl::StatusOr<StickFigures> figures =
      StickFiguresOf(*skeleton, *motion, CmuBodyPartMap(), frames);
  ASSERT_TRUE(figures.ok()) << figures.status();

  const absl::StatusOr<Rig> rig = RigOf(*skeleton);
  ASSERT_TRUE(rig.ok());
  ASSERT_EQ(figures->joints.size(), rig->joints.size());
  EXPECT_EQ(figures->frames, frames);
  EXPECT_EQ(figures->fps, motion->fps);
  const absl::StatusOr<RigMotion> pose = PoseOf(*skeleton, *rig, *motion);
  ASSERT_TRUE(pose.ok());
  const std::vector<Eigen::Vector3d> all = JointPositions(*rig, *pose);
  const std::size_t joints = rig->joints.size();
  ASSERT_EQ(figures->positions.size(), frames.size() * joints);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (std::size_t j = 0; j < joints; ++j) {
      EXPECT_EQ(figures->positions[f * joints + j], all[frames[f] * joints + j]) << f << " " << j;
    }
  }
  for (std::size_t j = 0; j < joints; ++j) {
    EXPECT_EQ(figures->joints[j].parent, rig->joints[j].parent);
    EXPECT_TRUE(figures->joints[j].part.has_value()) << figures->joints[j].name;
  }
  EXPECT_EQ(figures->joints[0].part, BodyPart::kTorso);
  EXPECT_EQ(figures->joints[JointNamed(*figures, "head")].part, BodyPart::kTorso);
  EXPECT_EQ(figures->joints[JointNamed(*figures, "lhumerus")].part, BodyPart::kArms);
  EXPECT_EQ(figures->joints[JointNamed(*figures, "rfemur")].part, BodyPart::kLegs);
  // A bone's tip takes its bone's part.
  EXPECT_EQ(figures->joints[JointNamed(*figures, "ltoes end")].part, BodyPart::kLegs);
  EXPECT_EQ(figures->up_axis, 1);
  EXPECT_EQ(figures->up_sign, 1);

  EXPECT_EQ(StickFiguresOf(*skeleton, *motion, CmuBodyPartMap(), {316}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(StickFiguresTest, BvhClipFiguresPlaceItsJointsByName) {
  const absl::StatusOr<BvhClip> clip = ParseBvh(ReadTestData("bvh/01_01.bvh"));
  ASSERT_TRUE(clip.ok()) << clip.status();
  const absl::StatusOr<BodyPartMap> map = MapBvhJoints(clip->skeleton);
  ASSERT_TRUE(map.ok()) << map.status();
  const absl::StatusOr<StickFigures> figures = StickFiguresOf(
      clip->skeleton, clip->motion, *map, EvenlySpacedFrames(clip->motion.frame_count(), 4));
  ASSERT_TRUE(figures.ok()) << figures.status();
  EXPECT_EQ(figures->frames.size(), 4u);
  EXPECT_EQ(figures->joints.size(), clip->skeleton.joints.size());
  int arms = 0, legs = 0;
  for (const StickFigures::Joint& joint : figures->joints) {
    EXPECT_TRUE(joint.part.has_value()) << joint.name;
    arms += joint.part == BodyPart::kArms;
    legs += joint.part == BodyPart::kLegs;
  }
  EXPECT_GT(arms, 4);
  EXPECT_GT(legs, 4);
  EXPECT_EQ(figures->up_axis, 1);  // cgspeed's BVH keeps CMU's y up
  EXPECT_EQ(figures->up_sign, 1);
}

}  // namespace
}  // namespace motionq
