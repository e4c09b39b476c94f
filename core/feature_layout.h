// How one skeleton's frames become window features under either feature version
// (core/window_features.h), for ASF and BVH skeletons alike.
//
// Version 1 (channel values, the default) takes each body part's channel values as they are. For
// a BVH converted from CMU's data, whose joints carry cgspeed's names (Hips, LHipJoint,
// LeftUpLeg, ..., LThumb) or the ASF's (root, lhipjoint, lfemur, ..., as motionq's export
// writes them), the rotations are first turned back into the AMC's channel values: a
// BVH joint's rotation is about the world-aligned rest frame, an AMC bone's about the bone's own
// axes, and CMU's skeletons all use one set of bone axes, so R = C^-1 L C with C those axes,
// taken as Euler angles in the ASF's XYZ order and restricted to the bone's dofs. Such a BVH
// then gives the features of the AMC it came from (to the BVH's printed precision). Any other BVH
// gives its own channel values, which are Euler angles about other frames than an ASF's: it is
// comparable with AMC clips only approximately (first order in the angles).
// Version 2 (joint rotations, core/rig_features.h) is the same for every rig with the same rest
// pose, with no special case.
//
// Functions are pure and thread-safe; a FeatureLayout is a plain value.
#ifndef MOTIONQ_CORE_FEATURE_LAYOUT_H_
#define MOTIONQ_CORE_FEATURE_LAYOUT_H_

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body_parts.h"
#include "core/bvh_skeleton.h"
#include "core/motion.h"
#include "core/rig_features.h"
#include "core/skeleton.h"
#include "core/symbol.h"
#include "core/window_features.h"

namespace motionq {

// A BVH of a CMU skeleton: per rotating joint, its rotation channels and the CMU bone's axes.
struct CmuChannelConversion {
  struct Joint {
    int count = 0;                                  // rotation channels, in multiplication order
    std::array<int, 3> axis{};                      // 0, 1, 2 for X, Y, Z
    std::array<int, 3> column{};                    // frame columns
    std::array<int, 3> column_of_axis{-1, -1, -1};  // where the X, Y, Z angles go
    std::array<bool, 3> dof{};                      // whether the CMU bone has rx, ry, rz
    Eigen::Quaterniond bone_axes = Eigen::Quaterniond::Identity();  // C
  };
  std::vector<Joint> joints;
};

struct FeatureLayout {
  BodyPartChannels channels;                // version 1's columns per part
  std::optional<CmuChannelConversion> cmu;  // a BVH of a CMU skeleton (version 1)
  // Version 2; its error when the rest pose does not allow it (reported only if asked for).
  absl::StatusOr<RigFeatureLayout> rig = absl::UnknownError("no version 2 layout");
};

// INVALID_ARGUMENT as ResolveBodyParts for version 1; version 2's own errors wait in `rig`.
absl::StatusOr<FeatureLayout> FeatureLayoutOf(const Skeleton& skeleton,
                                              const BodyPartMap& map = CmuBodyPartMap());
// `map` places the joints (MapBvhJoints).
absl::StatusOr<FeatureLayout> FeatureLayoutOf(const BvhSkeleton& skeleton, const BodyPartMap& map);

// Whether the BVH skeleton's rotating joints are exactly CMU's, under cgspeed's joint names or
// the ASF's segment names (compared ignoring case).
bool IsCmuBvhRig(const BvhSkeleton& skeleton);

// The frames as version 1 reads them: `motion` itself, or for a CMU BVH the AMC channel values
// in the BVH's rotation columns (0 where the CMU bone has no such dof).
Motion ChannelValuesOf(const Motion& motion, const FeatureLayout& layout);

// Window features under config.version.
absl::StatusOr<FeatureMatrix> ExtractFeatures(const Motion& motion, const FeatureLayout& layout,
                                              const FeatureConfig& config);

}  // namespace motionq

#endif  // MOTIONQ_CORE_FEATURE_LAYOUT_H_
