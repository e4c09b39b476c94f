// A BVH (Biovision hierarchy) skeleton: joints, their rest offsets and the channels a frame of
// the MOTION section fills.
//
// A BvhSkeleton is a plain value: copyable, immutable after the reader builds it, and safe to
// share between threads for reading.
#ifndef MOTIONQ_CORE_BVH_SKELETON_H_
#define MOTIONQ_CORE_BVH_SKELETON_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motionq {

enum class BvhChannel : std::uint8_t {
  kXposition,
  kYposition,
  kZposition,
  kXrotation,
  kYrotation,
  kZrotation,
};

// "Xposition", ..., "Zrotation", as BVH spells them.
std::string_view BvhChannelName(BvhChannel channel);
// Case-insensitive; nullopt for anything else.
std::optional<BvhChannel> ParseBvhChannel(std::string_view name);
inline bool IsRotation(BvhChannel channel) { return channel >= BvhChannel::kXrotation; }
// 0, 1, 2 for X, Y, Z.
inline int AxisOf(BvhChannel channel) { return static_cast<int>(channel) % 3; }

// The ROOT, a JOINT or an End Site. An End Site has a name derived from its parent
// ("LeftToeBase End Site"), an offset and no channels.
struct BvhJoint {
  std::string name;  // as written in the file; matched case-insensitively
  int parent = -1;   // joint index; -1 for the root
  bool end_site = false;
  std::array<double, 3> offset{};  // from the parent, in the parent's frame at rest
  // In file order, which is the order of the frame's values and, for rotations, the order in
  // which the rotation matrices multiply (ZYX: R = Rz * Ry * Rx, applied to x first).
  std::vector<BvhChannel> channels;
  std::vector<int> children;  // joint indices
};

struct BvhSkeleton {
  // Depth-first in file order: the root first, every parent before its children.
  std::vector<BvhJoint> joints;
  // channel_offset[j] is the first frame column of joint j; size joints.size() + 1.
  std::vector<int> channel_offset;

  int channel_count() const { return channel_offset.empty() ? 0 : channel_offset.back(); }
  // Index of the joint named `name` (case-insensitive, End Sites excluded), or nullopt.
  std::optional<int> FindJoint(std::string_view name) const;
};

}  // namespace motionq

#endif  // MOTIONQ_CORE_BVH_SKELETON_H_
