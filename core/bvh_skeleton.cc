#include "core/bvh_skeleton.h"

#include "core/internal/text_scanner.h"

namespace motionq {

std::string_view BvhChannelName(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::kXposition:
      return "Xposition";
    case BvhChannel::kYposition:
      return "Yposition";
    case BvhChannel::kZposition:
      return "Zposition";
    case BvhChannel::kXrotation:
      return "Xrotation";
    case BvhChannel::kYrotation:
      return "Yrotation";
    case BvhChannel::kZrotation:
      return "Zrotation";
  }
  return "?";
}

std::optional<BvhChannel> ParseBvhChannel(std::string_view name) {
  for (BvhChannel channel :
       {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition,
        BvhChannel::kXrotation, BvhChannel::kYrotation, BvhChannel::kZrotation}) {
    if (internal::EqualsIgnoreCase(name, BvhChannelName(channel))) return channel;
  }
  return std::nullopt;
}

std::optional<int> BvhSkeleton::FindJoint(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (!joints[i].end_site && internal::EqualsIgnoreCase(joints[i].name, name)) {
      return static_cast<int>(i);
    }
  }
  return std::nullopt;
}

}  // namespace motionq
