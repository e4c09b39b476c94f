// Writes BVH text.
//
// Numbers are written in the shortest form that reads back to the same double, so a BvhSkeleton
// and Motion written and read again (core/bvh_reader.h) are equal value for value; the frame
// time is 1 / fps, which the reader turns back into the same rate. Lines end in LF, blocks are
// indented with tabs, and a joint without channels has no CHANNELS line.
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

}  // namespace motionq

#endif  // MOTIONQ_CORE_BVH_WRITER_H_
