// Which body part (torso, arms, legs) the joints of a rig belong to, judged by their names, so
// that BVH files from different capture systems and exporters need no hand-made table.
//
// Names are read case-insensitively after dropping a namespace ("mixamorig:", "Character1:" or
// anything up to the last ':' or '|') and a 3ds Max "Bip01 " prefix, and split into words at
// blanks, '_', '-', '.' and lower-to-upper case changes. Then, in this order:
//   the root joint, and head, neck, jaw, eye, skull, nose          -> torso
//   shoulder, collar, clavicle, scapula, arm (upper arm, forearm, UArm, FArm), humerus, elbow,
//   radius, ulna, wrist, hand, palm, carpal, finger, thumb, index, middle, ring, pinky, little
//                                                                  -> arms
//   leg (up leg, upper leg, lower leg), thigh, femur, knee, calf, shin, tibia, fibula, ankle,
//   foot, heel, ball, toe, and hip with a side (LeftHip, LHipJoint, hip_l)  -> legs
//   hips, hip, pelvis, root, spine, chest, abdomen, ab, waist, back, torso, thorax, trunk, and
//   the vertebrae C1-C7, T1-T12, L1-L5, S1                          -> torso
// This covers CMU's ASF and cgspeed's BVH (lfemur, LeftUpLeg, LHipJoint, ...), Mixamo
// (mixamorig:LeftForeArm), Biovision and MotionBuilder (Hips, Chest, LeftCollar, LeftShoulder,
// LeftElbow, LeftWrist, LeftHip, LeftKnee, LeftAnkle), 3ds Max Biped (Bip01 L Thigh), Unreal
// (thigh_l, calf_l, upperarm_l), Blender (forearm.L), OptiTrack (LUArm, LShin) and Xsens
// (RightUpperLeg, T8, L5).
//
// A body part map (a mapping file) overrides the names: its entries place joints first, and
// may send a joint to `ignored`. Stateless and thread-safe.
#ifndef MOTIONQ_CORE_RIG_MAPPING_H_
#define MOTIONQ_CORE_RIG_MAPPING_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body_parts.h"
#include "core/bvh_skeleton.h"

namespace motionq {

// The part a joint's name suggests, or nullopt when it suggests none. The root is torso
// whatever its name.
std::optional<BodyPart> GuessBodyPart(std::string_view joint_name, bool is_root);

// A body part map for every joint of the skeleton that has a rotation channel (the others do
// not move the features): from `overrides` when it names the joint, else from GuessBodyPart.
// INVALID_ARGUMENT naming every joint that neither places (and suggesting a mapping file), or
// naming a body part that ends up with no joint.
absl::StatusOr<BodyPartMap> MapBvhJoints(const BvhSkeleton& skeleton,
                                         const BodyPartMap* overrides = nullptr);

// A mapping file: one "joint part" pair per line, the part (torso, arms, legs or ignored) being
// the last word, so joint names may hold blanks; '#' starts a comment; blank lines, CRLF or LF.
// INVALID_ARGUMENT with "<source>:<line>: ..." for an unknown part, a line without a joint or a
// joint named twice (ignoring case).
absl::StatusOr<BodyPartMap> ParseBodyPartMap(std::string_view text,
                                             std::string_view source_name = "<body parts>");

// The map as a mapping file, one line per entry in entry order.
std::string BodyPartMapText(const BodyPartMap& map);

}  // namespace motionq

#endif  // MOTIONQ_CORE_RIG_MAPPING_H_
