#include "core/kinematics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/bvh_reader.h"
#include "tests/core/acclaim_test_util.h"

namespace motionq {
namespace {

using ::motionq::testing::kTinyAsf;
using ::motionq::testing::TestDataPath;

constexpr double kDegree = std::numbers::pi / 180;

int JointNamed(const Rig& rig, const std::string& name) {
  for (int j = 0; j < rig.joint_count(); ++j) {
    if (rig.joints[j].name == name) return j;
  }
  ADD_FAILURE() << "no joint " << name;
  return 0;
}

// Joint positions of `motion` on `skeleton` (ASF or BVH), empty after a reported failure.
template <typename SkeletonType>
std::vector<Eigen::Vector3d> Positions(const SkeletonType& skeleton, const Motion& motion) {
  absl::StatusOr<Rig> rig = RigOf(skeleton);
  EXPECT_TRUE(rig.ok()) << rig.status();
  if (!rig.ok()) return {};
  absl::StatusOr<RigMotion> pose = PoseOf(skeleton, *rig, motion);
  EXPECT_TRUE(pose.ok()) << pose.status();
  if (!pose.ok()) return {};
  return JointPositions(*rig, *pose);
}

TEST(KinematicsTest, EulerRotationAppliesTheFirstAxisFirst) {
  const Eigen::Vector3d angles(0.3, -0.7, 1.1);
  const Eigen::Quaterniond xyz = EulerRotation("XYZ", angles);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_TRUE(xyz.toRotationMatrix().isApprox(expected, 1e-12));
  const Eigen::Matrix3d zyx = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
  EXPECT_TRUE(EulerRotation("zyx", angles).toRotationMatrix().isApprox(zyx, 1e-12));
}

// fairmotion's chain: base at (-3, 6, 5), child1 (0, 5, 0) above it, child2 (-5, 0, 0) beside
// child1, child3 (0, 3, 0) above child2; only child2 turns, about X (-90 degrees, then back and
// forth).
TEST(KinematicsTest, BvhChainByHand) {
  absl::StatusOr<BvhClip> clip = ReadBvhFile(TestDataPath("bvh/sinusoidal.bvh"));
  ASSERT_TRUE(clip.ok()) << clip.status();
  const std::vector<Eigen::Vector3d> p = Positions(clip->skeleton, clip->motion);
  ASSERT_EQ(p.size(), 4u * 120);
  const int joints = 4;
  EXPECT_EQ(clip->motion.frames()(30, 9), -60.0);
  for (int frame : {0, 30, 45, 90}) {
    const double angle = clip->motion.frames()(frame, 9) * kDegree;
    const Eigen::Vector3d base(-3, 6, 5);
    const Eigen::Vector3d child1 = base + Eigen::Vector3d(0, 5, 0);
    const Eigen::AngleAxisd turn(angle, Eigen::Vector3d::UnitX());
    const Eigen::Vector3d child2 = child1 + Eigen::Vector3d(-5, 0, 0);
    const Eigen::Vector3d child3 = child2 + turn * Eigen::Vector3d(0, 3, 0);
    const Eigen::Vector3d* at = p.data() + frame * joints;
    EXPECT_TRUE(at[0].isApprox(base, 1e-12)) << frame;
    EXPECT_TRUE(at[1].isApprox(child1, 1e-12)) << frame;
    EXPECT_TRUE(at[2].isApprox(child2, 1e-12)) << frame;
    EXPECT_TRUE(at[3].isApprox(child3, 1e-12)) << frame << ": " << at[3].transpose();
  }
}

TEST(KinematicsTest, BvhChannelOrderAndJointTranslation) {
  absl::StatusOr<BvhClip> clip = ParseBvh(R"(HIERARCHY
ROOT a
{
  OFFSET 10 0 0
  CHANNELS 3 Yrotation Zrotation Xrotation
  JOINT b
  {
    OFFSET 0 1 0
    CHANNELS 2 Zposition Xrotation
    End Site
    {
      OFFSET 0 0 2
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.01
90 90 0 7 90
)");
  ASSERT_TRUE(clip.ok()) << clip.status();
  const std::vector<Eigen::Vector3d> p = Positions(clip->skeleton, clip->motion);
  ASSERT_EQ(p.size(), 3u);
  // Root: R = Ry(90) * Rz(90); it has no position channels, so it stays at its offset.
  const Eigen::Quaterniond root(Eigen::AngleAxisd(90 * kDegree, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(90 * kDegree, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(p[0].isApprox(Eigen::Vector3d(10, 0, 0), 1e-12));
  // b's Zposition replaces its offset's z: (0, 1, 7).
  const Eigen::Vector3d b = p[0] + root * Eigen::Vector3d(0, 1, 7);
  EXPECT_TRUE(p[1].isApprox(b, 1e-12)) << p[1].transpose();
  const Eigen::Vector3d tip = b + root * Eigen::AngleAxisd(90 * kDegree, Eigen::Vector3d::UnitX()) *
                                      Eigen::Vector3d(0, 0, 2);
  EXPECT_TRUE(p[2].isApprox(tip, 1e-12)) << p[2].transpose();
}

// kTinyAsf: lfemur's axis is turned 20 degrees about Z, so its rx turns it about that tilted X.
TEST(KinematicsTest, AsfBoneRotatesAboutItsOwnAxes) {
  absl::StatusOr<Skeleton> skeleton = ParseAsf(kTinyAsf);
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  absl::StatusOr<Rig> rig = RigOf(*skeleton);
  ASSERT_TRUE(rig.ok()) << rig.status();
  ASSERT_EQ(rig->joint_count(), 5);  // root, lhipjoint, lfemur, ltibia, ltibia's tip
  EXPECT_EQ(rig->joints[4].name, "ltibia end");
  EXPECT_TRUE(rig->joints[4].end);
  EXPECT_FALSE(rig->joints[1].rotates);
  EXPECT_TRUE(rig->joints[2].rotates);
  Motion motion;
  motion.channel_count = 10;
  // root at (1, 2, 3) turned 30 degrees about Y; lfemur rx 40; ltibia rx 50.
  motion.values = {1, 2, 3, 0, 30, 0, 40, 0, 0, 50};
  const std::vector<Eigen::Vector3d> p = Positions(*skeleton, motion);
  ASSERT_EQ(p.size(), 5u);

  const Eigen::Quaterniond root(Eigen::AngleAxisd(30 * kDegree, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond axis(Eigen::AngleAxisd(20 * kDegree, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d tilted_x = axis * Eigen::Vector3d::UnitX();
  const Eigen::Quaterniond femur = root * Eigen::AngleAxisd(40 * kDegree, tilted_x);
  const Eigen::Quaterniond tibia = femur * Eigen::AngleAxisd(50 * kDegree, tilted_x);
  const Eigen::Vector3d hip =
      Eigen::Vector3d(1, 2, 3) + root * (2.6 * Eigen::Vector3d(0.6, -0.6, 0.3));
  const Eigen::Vector3d knee = hip + femur * (6.9 * Eigen::Vector3d(0.34, -0.94, 0));
  const Eigen::Vector3d ankle = knee + tibia * (7.4 * Eigen::Vector3d(0.34, -0.94, 0));
  EXPECT_TRUE(p[0].isApprox(Eigen::Vector3d(1, 2, 3), 1e-12));
  EXPECT_TRUE(p[1].isApprox(p[0], 1e-12));  // lhipjoint starts at the root
  EXPECT_TRUE(p[2].isApprox(hip, 1e-12)) << p[2].transpose();
  EXPECT_TRUE(p[3].isApprox(knee, 1e-12)) << p[3].transpose();
  EXPECT_TRUE(p[4].isApprox(ankle, 1e-12)) << p[4].transpose();
}

TEST(KinematicsTest, RejectsMismatchedMotionAndBadAxisOrders) {
  absl::StatusOr<Skeleton> skeleton = ParseAsf(kTinyAsf);
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  absl::StatusOr<Rig> rig = RigOf(*skeleton);
  ASSERT_TRUE(rig.ok()) << rig.status();
  Motion motion;
  motion.channel_count = 9;
  motion.values.assign(9, 0.0);
  EXPECT_EQ(PoseOf(*skeleton, *rig, motion).status().code(), absl::StatusCode::kInvalidArgument);
  Skeleton bad = *skeleton;
  bad.segments[2].axis_order = "XXZ";
  absl::Status status = RigOf(bad).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("lfemur: axis order 'XXZ'"), std::string::npos) << status;
}

// cgspeed's BVH of CMU 01_01 against the AMC it was made from (tests/data/bvh/README.md).
class CgspeedAgreementTest : public ::testing::Test {
 protected:
  // ASF segment -> cgspeed joint; a tip "<bone> end" -> "<joint> End Site".
  static const std::map<std::string, std::string>& Names() {
    static const auto* names =
        new std::map<std::string, std::string>{{"root", "Hips"},
                                               {"lhipjoint", "LHipJoint"},
                                               {"lfemur", "LeftUpLeg"},
                                               {"ltibia", "LeftLeg"},
                                               {"lfoot", "LeftFoot"},
                                               {"ltoes", "LeftToeBase"},
                                               {"rhipjoint", "RHipJoint"},
                                               {"rfemur", "RightUpLeg"},
                                               {"rtibia", "RightLeg"},
                                               {"rfoot", "RightFoot"},
                                               {"rtoes", "RightToeBase"},
                                               {"lowerback", "LowerBack"},
                                               {"upperback", "Spine"},
                                               {"thorax", "Spine1"},
                                               {"lowerneck", "Neck"},
                                               {"upperneck", "Neck1"},
                                               {"head", "Head"},
                                               {"lclavicle", "LeftShoulder"},
                                               {"lhumerus", "LeftArm"},
                                               {"lradius", "LeftForeArm"},
                                               {"lwrist", "LeftHand"},
                                               {"lhand", "LeftFingerBase"},
                                               {"lfingers", "LFingers"},
                                               {"lthumb", "LThumb"},
                                               {"rclavicle", "RightShoulder"},
                                               {"rhumerus", "RightArm"},
                                               {"rradius", "RightForeArm"},
                                               {"rwrist", "RightHand"},
                                               {"rhand", "RightFingerBase"},
                                               {"rfingers", "RFingers"},
                                               {"rthumb", "RThumb"}};
    return *names;
  }

  static std::string BvhNameOf(const std::string& asf_joint) {
    const std::string tip = " end";
    if (asf_joint.size() > tip.size() && asf_joint.ends_with(tip)) {
      return Names().at(asf_joint.substr(0, asf_joint.size() - tip.size())) + " End Site";
    }
    return Names().at(asf_joint);
  }

  // The largest distance between corresponding joints over AMC frames [0, frames), with BVH
  // frame f + 1 against AMC frame f.
  static double LargestDistance(const std::string& asf_path, const std::string& amc_path,
                                const std::string& bvh_path) {
    absl::StatusOr<Skeleton> skeleton = ReadAsfFile(asf_path);
    EXPECT_TRUE(skeleton.ok()) << skeleton.status();
    // cgspeed gives the thorax and the wrists no length; so does this copy of the ASF.
    for (Segment& segment : skeleton->segments) {
      if (segment.name == "thorax" || segment.name == "lwrist" || segment.name == "rwrist") {
        segment.length = 0;
      }
    }
    absl::StatusOr<Motion> amc = ReadAmcFile(amc_path, *skeleton);
    EXPECT_TRUE(amc.ok()) << amc.status();
    absl::StatusOr<BvhClip> bvh = ReadBvhFile(bvh_path);
    EXPECT_TRUE(bvh.ok()) << bvh.status();
    EXPECT_EQ(bvh->motion.frame_count(), amc->frame_count() + 1);
    absl::StatusOr<Rig> asf_rig = RigOf(*skeleton);
    absl::StatusOr<Rig> bvh_rig = RigOf(bvh->skeleton);
    EXPECT_TRUE(asf_rig.ok() && bvh_rig.ok());
    EXPECT_EQ(asf_rig->joint_count(), bvh_rig->joint_count());
    absl::StatusOr<RigMotion> asf_pose = PoseOf(*skeleton, *asf_rig, *amc);
    absl::StatusOr<RigMotion> bvh_pose = PoseOf(bvh->skeleton, *bvh_rig, bvh->motion);
    EXPECT_TRUE(asf_pose.ok() && bvh_pose.ok());
    const std::vector<Eigen::Vector3d> asf = JointPositions(*asf_rig, *asf_pose);
    const std::vector<Eigen::Vector3d> cgspeed = JointPositions(*bvh_rig, *bvh_pose);
    std::vector<int> counterpart;
    for (const RigJoint& joint : asf_rig->joints) {
      counterpart.push_back(JointNamed(*bvh_rig, BvhNameOf(joint.name)));
    }
    const int joints = asf_rig->joint_count();
    double largest = 0;
    for (int f = 0; f < amc->frame_count(); ++f) {
      for (int j = 0; j < joints; ++j) {
        const Eigen::Vector3d& a = asf[static_cast<std::size_t>(f) * joints + j];
        const Eigen::Vector3d& b =
            cgspeed[static_cast<std::size_t>(f + 1) * joints + counterpart[j]];
        largest = std::max(largest, (a - b).norm());
      }
    }
    return largest;
  }
};

// cgspeed keeps the ASF's unit (BVH offset = direction x length as written, scale 1) and gives the
// thorax and wrists no length; every other offset is the ASF's.
TEST_F(CgspeedAgreementTest, OffsetsAreTheAsfBonesButThreeDropped) {
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath("bvh/01.asf"));
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  absl::StatusOr<BvhClip> bvh = ReadBvhFile(TestDataPath("bvh/01_01.bvh"));
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  absl::StatusOr<Rig> asf_rig = RigOf(*skeleton);
  absl::StatusOr<Rig> bvh_rig = RigOf(bvh->skeleton);
  ASSERT_TRUE(asf_rig.ok() && bvh_rig.ok());
  int dropped = 0;
  for (const RigJoint& joint : asf_rig->joints) {
    const RigJoint& other = bvh_rig->joints[JointNamed(*bvh_rig, BvhNameOf(joint.name))];
    if ((joint.offset - other.offset).norm() < 1e-4) continue;
    EXPECT_EQ(other.offset.norm(), 0) << joint.name;
    ++dropped;
  }
  // lowerneck, both clavicles (after the thorax); lhand, lthumb and their right twins (after a
  // wrist).
  EXPECT_EQ(dropped, 7);
}

// Tolerance: cgspeed prints angles and positions to 4 decimals. A rounding of 5e-5 degrees
// (8.7e-7 rad) in each of the 3 angles of each of the (at most 8) joints above a point, each
// acting on a lever of at most the body's size (about 40 units), adds up to at worst
// 3 x 8 x 8.7e-7 x 40 = 8e-4 units, plus 5e-5 of root position: 1e-3 units, which is 0.06 mm
// (a CMU unit is 1/0.45 inch). A wrong axis, order or sign moves joints by whole units. Measured:
// 9e-5 units over all 2,751 frames.
constexpr double kCgspeedTolerance = 1e-3;

TEST_F(CgspeedAgreementTest, JointPositionsAgreeOnTheShippedExcerpt) {
  const double largest = LargestDistance(TestDataPath("bvh/01.asf"), TestDataPath("bvh/01_01.amc"),
                                         TestDataPath("bvh/01_01.bvh"));
  EXPECT_LT(largest, kCgspeedTolerance);
  std::printf("largest distance between corresponding joints: %.3g units\n", largest);
}

TEST_F(CgspeedAgreementTest, JointPositionsAgreeOnTheWholeClipWhenPresent) {
  const std::filesystem::path shared(MOTIONQ_SHARED_DATA_DIR);
  if (!std::filesystem::exists(shared / "bvh" / "01_01.bvh")) {
    GTEST_SKIP() << "no shared data in " << shared;
  }
  const double largest =
      LargestDistance((shared / "cmu" / "01.asf").string(), (shared / "cmu" / "01_01.amc").string(),
                      (shared / "bvh" / "01_01.bvh").string());
  EXPECT_LT(largest, kCgspeedTolerance);
  std::printf("largest distance between corresponding joints: %.3g units\n", largest);
}

}  // namespace
}  // namespace motionq
