// Writes BVH text, and converts ASF/AMC clips to BVH.
//
// Numbers are written in the shortest form that reads back to the same double, so a BvhSkeleton
// and Motion written and read again (core/bvh_reader.h) are equal value for value; the frame
// time is 1 / fps, which the reader turns back into the same rate. Lines end in LF, blocks are
// indented with tabs, and a joint without channels has no CHANNELS line.
//
// Conversion from ASF/AMC goes through the rig of core/kinematics.h: one BVH joint per ASF
// segment, at the start of its bone, named as the segment, with the segment's rig offset; an
// End Site at the tip of every leaf bone. The root has the channels Xposition Yposition
// Zposition Zrotation Yrotation Xrotation, every other joint Zrotation Yrotation Xrotation (a
// segment without rotation dofs too, at angle 0, as CMU's own BVH conversion does), holding the
// joint's rotation about its world-aligned rest frame. Euler angles are chosen to follow each
// other from frame to frame (no jumps of 360 degrees or between the two solutions), the first
// frame's with the middle angle in [-90, 90]. Forward kinematics of the result gives the AMC's
// joint positions (to rounding).
//
// Functions are pure and thread-safe.
#ifndef MOTIONQ_CORE_BVH_WRITER_H_
#define MOTIONQ_CORE_BVH_WRITER_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/bvh_reader.h"
#include "core/bvh_skeleton.h"
#include "core/motion.h"
#include "core/skeleton.h"

namespace motionq {

// The HIERARCHY section alone (what ParseBvhHierarchy reads).
std::string WriteBvhHierarchy(const BvhSkeleton& skeleton);

// The whole file. INVALID_ARGUMENT when the motion's channel count is not the skeleton's, it
// has no frames, or its fps is not positive.
absl::StatusOr<std::string> WriteBvh(const BvhSkeleton& skeleton, const Motion& motion);

// The BVH form of an AMC clip read with `skeleton`. INVALID_ARGUMENT as RigOf / PoseOf.
absl::StatusOr<BvhClip> BvhOfAcclaim(const Skeleton& skeleton, const Motion& motion);

}  // namespace motionq

#endif  // MOTIONQ_CORE_BVH_WRITER_H_
