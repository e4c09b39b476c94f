#include "core/bvh_writer.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/kinematics.h"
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

// The rig's joints depth-first, children in rig order: the order a BVH file lists them in.
std::vector<int> DepthFirstOrder(const Rig& rig) {
  std::vector<std::vector<int>> children(rig.joints.size());
  for (int j = 1; j < rig.joint_count(); ++j) {
    children[static_cast<std::size_t>(rig.joints[j].parent)].push_back(j);
  }
  std::vector<int> order;
  std::vector<int> pending = {0};
  while (!pending.empty()) {
    const int joint = pending.back();
    pending.pop_back();
    order.push_back(joint);
    const std::vector<int>& next = children[static_cast<std::size_t>(joint)];
    pending.insert(pending.end(), next.rbegin(), next.rend());
  }
  return order;
}

// `angle` plus the whole turns that bring it nearest `reference`.
double NearestTurn(double angle, double reference) {
  return angle + 2 * std::numbers::pi * std::round((reference - angle) / (2 * std::numbers::pi));
}

// Z, Y, X angles (radians) with R = Rz(z) * Ry(y) * Rx(x), the solution nearest `previous`.
Eigen::Vector3d ZyxAngles(const Eigen::Quaterniond& rotation, const Eigen::Vector3d* previous) {
  const Eigen::Matrix3d m = rotation.toRotationMatrix();
  const double y = std::asin(std::clamp(-m(2, 0), -1.0, 1.0));
  Eigen::Vector3d first;
  if (std::abs(m(2, 0)) < 1 - 1e-12) {
    first = {std::atan2(m(1, 0), m(0, 0)), y, std::atan2(m(2, 1), m(2, 2))};
  } else {
    // Gimbal lock: only z - x (y = 90) or z + x (y = -90) is determined; keep x at 0.
    first = {std::atan2(-m(0, 1), m(1, 1)), y, 0};
  }
  if (previous == nullptr) return first;
  Eigen::Vector3d second(first[0] + std::numbers::pi, std::numbers::pi - first[1],
                         first[2] + std::numbers::pi);
  for (Eigen::Vector3d* solution : {&first, &second}) {
    for (int i = 0; i < 3; ++i) (*solution)[i] = NearestTurn((*solution)[i], (*previous)[i]);
  }
  return (first - *previous).squaredNorm() <= (second - *previous).squaredNorm() ? first : second;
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

absl::StatusOr<BvhClip> BvhOfAcclaim(const Skeleton& skeleton, const Motion& motion) {
  MOTIONQ_ASSIGN_OR_RETURN(const Rig rig, RigOf(skeleton));
  MOTIONQ_ASSIGN_OR_RETURN(const RigMotion pose, PoseOf(skeleton, rig, motion));
  const std::vector<int> order = DepthFirstOrder(rig);
  std::vector<int> bvh_index(rig.joints.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    bvh_index[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
  }

  BvhClip clip;
  BvhSkeleton& bvh = clip.skeleton;
  bvh.channel_offset.push_back(0);
  for (const int r : order) {
    const RigJoint& source = rig.joints[static_cast<std::size_t>(r)];
    BvhJoint& joint = bvh.joints.emplace_back();
    joint.parent = source.parent < 0 ? -1 : bvh_index[static_cast<std::size_t>(source.parent)];
    joint.end_site = source.end;
    joint.name =
        source.end ? absl::StrCat(rig.joints[source.parent].name, " End Site") : source.name;
    joint.offset = {source.offset.x(), source.offset.y(), source.offset.z()};
    if (joint.parent < 0) {
      joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    }
    if (!source.end) {
      joint.channels.insert(joint.channels.end(), {BvhChannel::kZrotation, BvhChannel::kYrotation,
                                                   BvhChannel::kXrotation});
    }
    if (joint.parent >= 0) {
      bvh.joints[static_cast<std::size_t>(joint.parent)].children.push_back(
          static_cast<int>(bvh.joints.size()) - 1);
    }
    bvh.channel_offset.push_back(bvh.channel_offset.back() +
                                 static_cast<int>(joint.channels.size()));
  }

  Motion& out = clip.motion;
  out.fps = motion.fps;
  out.angle_unit = AngleUnit::kDegrees;
  out.channel_count = bvh.channel_count();
  out.values.resize(static_cast<std::size_t>(pose.frame_count) * out.channel_count);
  clip.declared_frames = pose.frame_count;
  std::vector<Eigen::Vector3d> previous(order.size());
  for (int f = 0; f < pose.frame_count; ++f) {
    double* row = out.values.data() + static_cast<std::size_t>(f) * out.channel_count;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const BvhJoint& joint = bvh.joints[i];
      if (joint.end_site) continue;
      double* values = row + bvh.channel_offset[i];
      if (joint.parent < 0) {
        const Eigen::Vector3d& position = pose.translation(f, order[i]);
        for (int k = 0; k < 3; ++k) *values++ = position[k];
      }
      previous[i] = ZyxAngles(pose.rotation(f, order[i]), f == 0 ? nullptr : &previous[i]);
      for (int k = 0; k < 3; ++k) values[k] = previous[i][k] * kDegreesPerRadian;
    }
  }
  return clip;
}

}  // namespace motionq
