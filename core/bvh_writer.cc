#include "core/bvh_writer.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "util/status.h"

namespace motionq {
namespace {

constexpr double kDegreesPerRadian = 180 / std::numbers::pi;

void AppendNumber(std::string* out, double value) {
  char buffer[32];
  if (value == 0) value = 0;  // no "-0"
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, error == std::errc() ? end : buffer);
}

void AppendJoint(const BvhSkeleton& skeleton, int index, int depth, std::string* out) {
  const BvhJoint& joint = skeleton.joints[static_cast<std::size_t>(index)];
  const std::string indent(static_cast<std::size_t>(depth), '\t');
  if (joint.end_site) {
    absl::StrAppend(out, indent, "End Site\n");
  } else {
    absl::StrAppend(out, indent, index == 0 ? "ROOT " : "JOINT ", joint.name, "\n");
  }
  absl::StrAppend(out, indent, "{\n", indent, "\tOFFSET");
  for (double component : joint.offset) {
    out->push_back(' ');
    AppendNumber(out, component);
  }
  out->push_back('\n');
  if (!joint.channels.empty()) {
    absl::StrAppend(out, indent, "\tCHANNELS ", joint.channels.size());
    for (BvhChannel channel : joint.channels) {
      out->push_back(' ');
      out->append(BvhChannelName(channel));
    }
    out->push_back('\n');
  }
  for (int child : joint.children) AppendJoint(skeleton, child, depth + 1, out);
  absl::StrAppend(out, indent, "}\n");
}

}  // namespace

std::string WriteBvhHierarchy(const BvhSkeleton& skeleton) {
  std::string out = "HIERARCHY\n";
  if (!skeleton.joints.empty()) AppendJoint(skeleton, 0, 0, &out);
  return out;
}

absl::StatusOr<std::string> WriteBvh(const BvhSkeleton& skeleton, const Motion& motion) {
  const int channels = skeleton.channel_count();
  if (motion.channel_count != channels) {
    return absl::InvalidArgumentError(absl::StrCat("the motion has ", motion.channel_count,
                                                   " channels, the skeleton ", channels));
  }
  if (motion.frame_count() == 0) return absl::InvalidArgumentError("the motion has no frames");
  if (!(motion.fps > 0) || !std::isfinite(motion.fps)) {
    return absl::InvalidArgumentError(absl::StrCat("fps must be positive, not ", motion.fps));
  }
  const double to_degrees = motion.angle_unit == AngleUnit::kRadians ? kDegreesPerRadian : 1.0;
  std::vector<bool> rotation(static_cast<std::size_t>(channels));
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const BvhJoint& joint = skeleton.joints[j];
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      rotation[static_cast<std::size_t>(skeleton.channel_offset[j]) + c] =
          IsRotation(joint.channels[c]);
    }
  }
  std::string out = WriteBvhHierarchy(skeleton);
  absl::StrAppend(&out, "MOTION\nFrames: ", motion.frame_count(), "\nFrame Time: ");
  AppendNumber(&out, 1 / motion.fps);
  out.push_back('\n');
  for (int f = 0; f < motion.frame_count(); ++f) {
    const double* row = motion.values.data() + static_cast<std::size_t>(f) * channels;
    for (int c = 0; c < channels; ++c) {
      if (c > 0) out.push_back(' ');
      AppendNumber(&out, rotation[static_cast<std::size_t>(c)] ? row[c] * to_degrees : row[c]);
    }
    out.push_back('\n');
  }
  return out;
}

}  // namespace motionq
