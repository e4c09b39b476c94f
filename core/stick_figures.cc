#include "core/stick_figures.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "core/kinematics.h"
#include "core/rig_mapping.h"
#include "util/status.h"

namespace motionq {
namespace {

// `source_name(j)` names rig joint j's segment or BVH joint; empty for an ASF bone's tip.
template <typename SourceName>
absl::StatusOr<StickFigures> FiguresOf(const Rig& rig, const RigMotion& pose,
                                       const BodyPartMap& map, const std::vector<int>& frames,
                                       const SourceName& source_name) {
  for (const int frame : frames) {
    if (frame < 0 || frame >= pose.frame_count) {
      return absl::InvalidArgumentError(
          absl::StrCat("frame ", frame, " is outside the clip's ", pose.frame_count, " frames"));
    }
  }
  StickFigures figures;
  for (int j = 0; j < rig.joint_count(); ++j) {
    const RigJoint& joint = rig.joints[j];
    StickFigures::Joint& out = figures.joints.emplace_back();
    out.name = joint.name;
    out.parent = joint.parent;
    const std::string source = source_name(j);
    if (!source.empty()) {
      const std::optional<BodyPart> mapped = map.Find(source);
      out.part = mapped && *mapped != BodyPart::kIgnored ? mapped : GuessBodyPart(source, j == 0);
    }
    if (!out.part && joint.parent >= 0) out.part = figures.joints[joint.parent].part;
  }
  // Forward kinematics of the chosen frames only.
  RigMotion chosen;
  chosen.fps = pose.fps;
  chosen.joint_count = pose.joint_count;
  chosen.frame_count = static_cast<int>(frames.size());
  for (const int frame : frames) {
    const std::size_t first = static_cast<std::size_t>(frame) * pose.joint_count;
    chosen.local_rotation.insert(chosen.local_rotation.end(), pose.local_rotation.begin() + first,
                                 pose.local_rotation.begin() + first + pose.joint_count);
    chosen.local_translation.insert(chosen.local_translation.end(),
                                    pose.local_translation.begin() + first,
                                    pose.local_translation.begin() + first + pose.joint_count);
  }
  figures.fps = pose.fps;
  figures.frames = frames;
  figures.positions = JointPositions(rig, chosen);

  Eigen::Vector3d torso = Eigen::Vector3d::Zero(), legs = Eigen::Vector3d::Zero();
  int torso_count = 0, legs_count = 0;
  for (std::size_t i = 0; i < figures.positions.size(); ++i) {
    const std::optional<BodyPart> part = figures.joints[i % figures.joints.size()].part;
    if (part == BodyPart::kTorso) {
      torso += figures.positions[i];
      ++torso_count;
    } else if (part == BodyPart::kLegs) {
      legs += figures.positions[i];
      ++legs_count;
    }
  }
  if (torso_count > 0 && legs_count > 0) {
    const Eigen::Vector3d rise = torso / torso_count - legs / legs_count;
    if (rise.norm() > 0) {
      rise.cwiseAbs().maxCoeff(&figures.up_axis);
      figures.up_sign = rise[figures.up_axis] > 0 ? 1 : -1;
    }
  }
  return figures;
}

}  // namespace

std::vector<int> EvenlySpacedFrames(int frame_count, int count) {
  std::vector<int> frames;
  if (frame_count <= 0 || count <= 0) return frames;
  if (count == 1) return {frame_count / 2};
  count = std::min(count, frame_count);
  for (int i = 0; i < count; ++i) {
    frames.push_back(static_cast<int>(static_cast<long long>(i) * (frame_count - 1) / (count - 1)));
  }
  return frames;
}

namespace {

// The segment (ASF) or joint (BVH) rig joint j stands for; empty for a tip.
std::string SourceName(const Skeleton& skeleton, const Rig& rig, int j) {
  const int source = rig.joints[j].source;
  return source >= 0 ? skeleton.segments[source].name : std::string();
}
std::string SourceName(const BvhSkeleton& skeleton, const Rig& rig, int j) {
  const int source = rig.joints[j].source;
  return source >= 0 && !skeleton.joints[source].end_site ? skeleton.joints[source].name
                                                          : std::string();
}

template <typename SkeletonType>
absl::StatusOr<StickFigures> FiguresOfSkeleton(const SkeletonType& skeleton, const Motion& motion,
                                               const BodyPartMap& map,
                                               const std::vector<int>& frames) {
  MOTIONQ_ASSIGN_OR_RETURN(const Rig rig, RigOf(skeleton));
  MOTIONQ_ASSIGN_OR_RETURN(const RigMotion pose, PoseOf(skeleton, rig, motion));
  return FiguresOf(rig, pose, map, frames, [&](int j) { return SourceName(skeleton, rig, j); });
}

}  // namespace

absl::StatusOr<StickFigures> StickFiguresOf(const Skeleton& skeleton, const Motion& motion,
                                            const BodyPartMap& map,
                                            const std::vector<int>& frames) {
  return FiguresOfSkeleton(skeleton, motion, map, frames);
}

absl::StatusOr<StickFigures> StickFiguresOf(const BvhSkeleton& skeleton, const Motion& motion,
                                            const BodyPartMap& map,
                                            const std::vector<int>& frames) {
  return FiguresOfSkeleton(skeleton, motion, map, frames);
}

}  // namespace motionq
