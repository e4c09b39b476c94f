#include "core/rig_mapping.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/bvh_reader.h"
#include "tests/core/acclaim_test_util.h"

namespace motionq {
namespace {

using ::motionq::testing::ExpectErrorAt;
using ::motionq::testing::TestDataPath;
using ::testing::HasSubstr;

struct Named {
  const char* name;
  BodyPart part;
};

constexpr BodyPart kT = BodyPart::kTorso;
constexpr BodyPart kA = BodyPart::kArms;
constexpr BodyPart kL = BodyPart::kLegs;

void ExpectParts(const std::vector<Named>& names) {
  for (const Named& named : names) {
    const std::optional<BodyPart> part = GuessBodyPart(named.name, /*is_root=*/false);
    EXPECT_EQ(part, named.part) << named.name << " -> " << (part ? BodyPartName(*part) : "nothing");
  }
}

TEST(RigMappingTest, CmuAsfBones) {
  ExpectParts({{"lhipjoint", kL}, {"lfemur", kL},    {"ltibia", kL},    {"lfoot", kL},
               {"ltoes", kL},     {"rhipjoint", kL}, {"lowerback", kT}, {"upperback", kT},
               {"thorax", kT},    {"lowerneck", kT}, {"upperneck", kT}, {"head", kT},
               {"lclavicle", kA}, {"lhumerus", kA},  {"lradius", kA},   {"lwrist", kA},
               {"lhand", kA},     {"lfingers", kA},  {"lthumb", kA},    {"rclavicle", kA}});
  EXPECT_EQ(GuessBodyPart("root", /*is_root=*/false), kT);
}

TEST(RigMappingTest, CgspeedAndMotionBuilderNames) {
  ExpectParts({{"LHipJoint", kL},    {"LeftUpLeg", kL},       {"LeftLeg", kL},
               {"LeftFoot", kL},     {"LeftToeBase", kL},     {"RHipJoint", kL},
               {"LowerBack", kT},    {"Spine", kT},           {"Spine1", kT},
               {"Neck", kT},         {"Neck1", kT},           {"Head", kT},
               {"LeftShoulder", kA}, {"LeftArm", kA},         {"LeftForeArm", kA},
               {"LeftHand", kA},     {"LeftFingerBase", kA},  {"LFingers", kA},
               {"LThumb", kA},       {"RightHandIndex1", kA}, {"LeftInHandMiddle", kA}});
}

TEST(RigMappingTest, MixamoNamespaces) {
  ExpectParts({{"mixamorig:Hips", kT},
               {"mixamorig:Spine2", kT},
               {"mixamorig:HeadTop_End", kT},
               {"mixamorig:LeftEye", kT},
               {"mixamorig:LeftShoulder", kA},
               {"mixamorig:LeftForeArm", kA},
               {"mixamorig:LeftHandPinky3", kA},
               {"mixamorig1:RightUpLeg", kL},
               {"MIXAMORIG:RIGHTTOEBASE", kL},
               {"Character1:LeftToe_End", kL}});
}

TEST(RigMappingTest, BiovisionNamesAndCase) {
  ExpectParts({{"Hips", kT},
               {"LeftHip", kL},
               {"LeftKnee", kL},
               {"LeftAnkle", kL},
               {"RightHip", kL},
               {"Chest", kT},
               {"Chest2", kT},
               {"LeftCollar", kA},
               {"LeftShoulder", kA},
               {"LeftElbow", kA},
               {"LeftWrist", kA},
               {"righthip", kL},
               {"RIGHTELBOW", kA},
               {"neck", kT},
               {"HEAD", kT}});
}

TEST(RigMappingTest, OtherExporters) {
  ExpectParts({// 3ds Max Biped
               {"Bip01 Pelvis", kT},
               {"Bip01 Spine1", kT},
               {"Bip01 L Thigh", kL},
               {"Bip01 R Calf", kL},
               {"Bip01 L Toe0", kL},
               {"Bip01 L Clavicle", kA},
               {"Bip01 R UpperArm", kA},
               {"Bip01 L Finger01", kA},
               // Unreal
               {"pelvis", kT},
               {"spine_03", kT},
               {"thigh_l", kL},
               {"calf_r", kL},
               {"ball_l", kL},
               {"upperarm_l", kA},
               {"lowerarm_r", kA},
               {"thumb_01_l", kA},
               // Blender
               {"forearm.L", kA},
               {"shin.R", kL},
               {"hip_l", kL},
               // OptiTrack
               {"Ab", kT},
               {"LUArm", kA},
               {"RFArm", kA},
               {"LShin", kL},
               {"RToe", kL},
               // Xsens
               {"L5", kT},
               {"T12", kT},
               {"T8", kT},
               {"RightUpperLeg", kL},
               {"RightLowerLeg", kL},
               {"LeftUpperArm", kA}});
}

TEST(RigMappingTest, UnknownNamesSuggestNothing) {
  for (const char* name : {"Ponytail1", "Prop", "Sword", "joint17", "L9", "T13"}) {
    EXPECT_EQ(GuessBodyPart(name, /*is_root=*/false), std::nullopt) << name;
  }
  EXPECT_EQ(GuessBodyPart("Ponytail1", /*is_root=*/true), kT);
}

TEST(RigMappingTest, MapsCgspeedsCmuRig) {
  absl::StatusOr<BvhClip> clip = ReadBvhFile(TestDataPath("bvh/01_01.bvh"));
  ASSERT_TRUE(clip.ok()) << clip.status();
  absl::StatusOr<BodyPartMap> map = MapBvhJoints(clip->skeleton);
  ASSERT_TRUE(map.ok()) << map.status();
  // Every joint but the End Sites has channels: 31 joints, 7 torso, 14 arms, 10 legs.
  EXPECT_EQ(map->entries().size(), 31u);
  int count[4] = {};
  for (const BodyPartMap::Entry& entry : map->entries()) ++count[static_cast<int>(entry.part)];
  EXPECT_EQ(count[0], 7);
  EXPECT_EQ(count[1], 14);
  EXPECT_EQ(count[2], 10);
  EXPECT_EQ(map->Find("Hips"), kT);
  EXPECT_EQ(map->Find("LeftToeBase End Site"), std::nullopt);
}

constexpr char kPropRig[] = R"(HIERARCHY
ROOT Bip01
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Bip01 Spine
  {
    OFFSET 0 1 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Bip01 L UpperArm
    {
      OFFSET 1 0 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT Sword
      {
        OFFSET 1 0 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 1 0 0
        }
      }
    }
    JOINT Ponytail
    {
      OFFSET 0 1 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT Ribbon
      {
        OFFSET 0 1 0
        CHANNELS 0
      }
    }
  }
  JOINT Bip01 L Thigh
  {
    OFFSET 1 -1 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -1 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.01
0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
)";

TEST(RigMappingTest, UnmappableRigNamesTheJoints) {
  absl::StatusOr<BvhClip> clip = ParseBvh(kPropRig);
  ASSERT_TRUE(clip.ok()) << clip.status();
  absl::Status status = MapBvhJoints(clip->skeleton).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  // Ribbon has no channels, so it cannot matter.
  EXPECT_THAT(status.message(),
              HasSubstr("cannot place 2 joints of the rig in torso, arms or legs by name: "
                        "'Sword', 'Ponytail'; give a body part map"));
}

TEST(RigMappingTest, AMappingFileOverridesAndCompletesTheNames) {
  absl::StatusOr<BvhClip> clip = ParseBvh(kPropRig);
  ASSERT_TRUE(clip.ok()) << clip.status();
  absl::StatusOr<BodyPartMap> overrides =
      ParseBodyPartMap("# props\r\nSword ignored\nponytail   torso\n\nBip01 Spine  TORSO\n");
  ASSERT_TRUE(overrides.ok()) << overrides.status();
  absl::StatusOr<BodyPartMap> map = MapBvhJoints(clip->skeleton, &*overrides);
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(map->Find("Sword"), BodyPart::kIgnored);
  EXPECT_EQ(map->Find("Ponytail"), kT);
  EXPECT_EQ(map->Find("Bip01 L UpperArm"), kA);
  EXPECT_EQ(map->Find("Bip01 L Thigh"), kL);

  // An override wins over the name.
  absl::StatusOr<BodyPartMap> moved =
      ParseBodyPartMap("Sword ignored\nPonytail ignored\nBip01 L Thigh torso\n");
  ASSERT_TRUE(moved.ok()) << moved.status();
  absl::Status no_legs = MapBvhJoints(clip->skeleton, &*moved).status();
  EXPECT_EQ(no_legs.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(no_legs.message(), HasSubstr("no joint of the rig is in the legs"));
}

TEST(RigMappingTest, MappingFileRejections) {
  ExpectErrorAt(ParseBodyPartMap("Hips torso\nLeftArm\n", "map.txt").status(),
                absl::StatusCode::kInvalidArgument, "map.txt", 2,
                "expected 'joint part' (part: torso, arms, legs or ignored), got 'LeftArm'");
  ExpectErrorAt(ParseBodyPartMap("Hips torso\n\nLeftArm wings\n", "map.txt").status(),
                absl::StatusCode::kInvalidArgument, "map.txt", 3,
                "expected a body part (torso, arms, legs or ignored) after joint 'LeftArm', "
                "got 'wings'");
  ExpectErrorAt(ParseBodyPartMap("Hips torso\nHIPS legs\n", "map.txt").status(),
                absl::StatusCode::kInvalidArgument, "map.txt", 2,
                "joint 'HIPS' is placed twice (first at line 1)");
  ExpectErrorAt(ParseBodyPartMap(std::string("Hips\0 torso", 11), "map.txt").status(),
                absl::StatusCode::kInvalidArgument, "map.txt", 1, "binary data");
}

TEST(RigMappingTest, MappingFileRoundTrips) {
  absl::StatusOr<BodyPartMap> map = ParseBodyPartMap("Bip01 L Thigh legs\nSword ignored\n");
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(BodyPartMapText(*map), "Bip01 L Thigh legs\nSword ignored\n");
  absl::StatusOr<BodyPartMap> again = ParseBodyPartMap(BodyPartMapText(*map));
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(again->Find("bip01 l thigh"), kL);
}

}  // namespace
}  // namespace motionq
