// Forward kinematics for ASF/AMC and BVH clips through one common form, the rig.
//
// A Rig is a tree of joints, parents first, each with its rest offset from its parent in world
// axes (the BVH convention: at rest every joint's frame is aligned with the world's). A
// RigMotion holds, per frame, every joint's local rotation relative to that rest frame and its
// local translation (the rest offset unless a channel moves it). Then, with G the global
// rotation and p the position,
//   G_root = L_root,   p_root = t_root,   G_j = G_parent * L_j,   p_j = p_parent + G_parent * t_j.
//
// From ASF/AMC: one rig joint per segment, placed where the bone starts, plus an end joint at
// the tip of every leaf bone ("<bone> end"). A bone's AMC rotation R, taken about the bone's own
// axes, is L = C R C^-1 in world-aligned terms, C being the rotation of the bone's `axis` angles;
// both C and R compose in the bone's axis order (XYZ: R = Rz * Ry * Rx, x applied first), the
// root's in its `:root axis` order with `orientation` as its C. A child joint's offset is its
// parent bone's direction x length; the root's translation dofs give its position (else
// `:root position`).
// From BVH: one rig joint per joint and End Site, offsets as written; rotations multiply in
// channel order (ZYX: R = Rz * Ry * Rx); position channels replace the components of the
// joint's offset they name.
//
// Angles are converted from the motion's (or the ASF's) unit; lengths stay in the file's unit.
// Functions are pure and thread-safe; Rig and RigMotion are plain values.
#ifndef MOTIONQ_CORE_KINEMATICS_H_
#define MOTIONQ_CORE_KINEMATICS_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/bvh_skeleton.h"
#include "core/motion.h"
#include "core/skeleton.h"

namespace motionq {

struct RigJoint {
  std::string name;
  int parent = -1;  // index of an earlier joint; -1 for the root (joint 0)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // from the parent at rest, world axes
  // The ASF segment or BVH joint this joint stands for; -1 for an ASF bone's tip.
  int source = -1;
  bool end = false;      // a tip (ASF leaf bone end, BVH End Site): never rotates
  bool rotates = false;  // has a rotation dof or channel
};

struct Rig {
  std::vector<RigJoint> joints;  // joints[0] is the root; parents before children
  int joint_count() const { return static_cast<int>(joints.size()); }
};

struct RigMotion {
  double fps = kDefaultFps;
  int frame_count = 0;
  int joint_count = 0;
  // Row-major frames x joints.
  std::vector<Eigen::Quaterniond> local_rotation;
  std::vector<Eigen::Vector3d> local_translation;

  const Eigen::Quaterniond& rotation(int frame, int joint) const {
    return local_rotation[static_cast<std::size_t>(frame) * joint_count + joint];
  }
  const Eigen::Vector3d& translation(int frame, int joint) const {
    return local_translation[static_cast<std::size_t>(frame) * joint_count + joint];
  }
};

// INVALID_ARGUMENT when the skeleton's hierarchy is not a tree rooted at segment 0 (ASF) or an
// axis order is not a permutation of XYZ.
absl::StatusOr<Rig> RigOf(const Skeleton& skeleton);
absl::StatusOr<Rig> RigOf(const BvhSkeleton& skeleton);

// `rig` must come from RigOf of the same skeleton. INVALID_ARGUMENT when the motion's channel
// count is not the skeleton's.
absl::StatusOr<RigMotion> PoseOf(const Skeleton& skeleton, const Rig& rig, const Motion& motion);
absl::StatusOr<RigMotion> PoseOf(const BvhSkeleton& skeleton, const Rig& rig, const Motion& motion);

// World positions, row-major frames x joints.
std::vector<Eigen::Vector3d> JointPositions(const Rig& rig, const RigMotion& motion);

// The rotation of Euler angles (in radians) about the axes named by `order` ("XYZ", any case),
// the first applied first: for "XYZ", Rz(angles[2]) * Ry(angles[1]) * Rx(angles[0]).
Eigen::Quaterniond EulerRotation(const std::string& order, const Eigen::Vector3d& angles);

}  // namespace motionq

#endif  // MOTIONQ_CORE_KINEMATICS_H_
