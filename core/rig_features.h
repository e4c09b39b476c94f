// The frame matrix of feature version 2 ("joint rotations"), which ASF/AMC and BVH clips of the
// same motion share, so that both quantize to the same symbols.
//
// Version 1 takes the AMC channel values as they are: Euler angles about each bone's own axes,
// which a BVH does not have (its rotations are about the world-aligned rest frame of each joint,
// and in another order). Version 2 describes each joint's rotation by its rotation vector (axis
// times angle, in degrees): for a joint's world-aligned rotation C R C^-1 it is C times R's, an
// orthogonal change of the joint's three columns, and the largest singular value of a body part's
// window does not change under an orthogonal change of some of its columns. So the features do
// not depend on which axes or Euler order a file uses. For a rotation about one axis the rotation
// vector is the angle, as version 1's channel was. Per frame:
//   torso: root translation (3 columns, in 1/16 of the rest hip height: about one CMU ASF unit on
//          CMU skeletons, so a child and an adult, or centimetres and inches, agree), heading (the
//          root's rotation about the up axis, an angle the features unwrap), tilt (the rest of the
//          root's rotation, 3 columns), and every torso joint's rotation vector;
//   arms, legs: their joints' rotation vectors.
// The up axis is the world axis nearest to the rest pose's legs-to-torso direction; the heading
// is split off so that the direction a subject faces does not change the features. Rotation
// vectors are kept continuous over time (a rotation through 180 degrees does not flip). Columns
// that are zero in every frame are dropped (they change no singular value).
//
// Functions are pure and thread-safe; a RigFeatureLayout is a plain value.
#ifndef MOTIONQ_CORE_RIG_FEATURES_H_
#define MOTIONQ_CORE_RIG_FEATURES_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body_parts.h"
#include "core/bvh_skeleton.h"
#include "core/motion.h"
#include "core/skeleton.h"
#include "core/symbol.h"
#include "core/window_features.h"

namespace motionq {

// What version 2 reads from a skeleton's frames.
struct RigFeatureLayout {
  struct Joint {
    BodyPart part = BodyPart::kTorso;
    // The rotation is frame * R(axis[0], value[column[0]]) * ... * R(axis[count-1], ...) *
    // frame^-1, angles in the motion's unit.
    int count = 0;
    std::array<int, 3> axis{};
    std::array<int, 3> column{};
    Eigen::Quaterniond frame = Eigen::Quaterniond::Identity();
  };
  Joint root;                 // part torso
  std::vector<Joint> joints;  // the other rotating joints placed in a part
  std::array<int, 3> root_translation_column{-1, -1, -1};  // -1: the rest position's component
  Eigen::Vector3d root_rest_position = Eigen::Vector3d::Zero();
  int up_axis = 1;          // 0, 1, 2 for X, Y, Z
  double up_sign = 1;       // +1 or -1
  double length_scale = 1;  // root translation units per file length unit
  int channel_count = 0;    // of the motions this layout reads
};

// INVALID_ARGUMENT when a segment / joint with rotation dofs is not in `map` (ASF; BVH maps come
// from MapBvhJoints and place them all), a part gets no joint, or the rest pose has no
// measurable hip height (legs not below the root).
absl::StatusOr<RigFeatureLayout> RigFeatureLayoutOf(const Skeleton& skeleton,
                                                    const BodyPartMap& map = CmuBodyPartMap());
absl::StatusOr<RigFeatureLayout> RigFeatureLayoutOf(const BvhSkeleton& skeleton,
                                                    const BodyPartMap& map);

// The version 2 frame matrix (angles in degrees) and its part columns, for ExtractFeatures.
struct RigFrames {
  Motion frames;
  BodyPartChannels parts;
};
// INVALID_ARGUMENT when the motion's channel count is not the layout's or a value is not
// finite.
absl::StatusOr<RigFrames> RigFramesOf(const Motion& motion, const RigFeatureLayout& layout);

// Version 2 window features: RigFramesOf, then ExtractFeatures over its parts.
absl::StatusOr<FeatureMatrix> ExtractRigFeatures(const Motion& motion,
                                                 const RigFeatureLayout& layout,
                                                 const FeatureConfig& config);

}  // namespace motionq

#endif  // MOTIONQ_CORE_RIG_FEATURES_H_
