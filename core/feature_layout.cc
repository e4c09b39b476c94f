#include "core/feature_layout.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/internal/text_scanner.h"
#include "core/kinematics.h"
#include "util/status.h"

namespace motionq {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180;

// cgspeed's joint names for CMU's bones and the ASF's segment names (which motionq's own BVH
// conversion keeps, core/bvh_writer.h), with the bone's axes (the same in every CMU ASF) and
// rotation dofs.
struct CmuBone {
  const char* bvh_name;
  const char* asf_name;
  double axis[3];  // degrees, XYZ order
  bool rx, ry, rz;
};
constexpr CmuBone kCmuBones[] = {
    {"Hips", "root", {0, 0, 0}, true, true, true},
    {"LHipJoint", "lhipjoint", {0, 0, 0}, false, false, false},
    {"LeftUpLeg", "lfemur", {0, 0, 20}, true, true, true},
    {"LeftLeg", "ltibia", {0, 0, 20}, true, false, false},
    {"LeftFoot", "lfoot", {-90, 0, 20}, true, false, true},
    {"LeftToeBase", "ltoes", {-90, 0, 20}, true, false, false},
    {"RHipJoint", "rhipjoint", {0, 0, 0}, false, false, false},
    {"RightUpLeg", "rfemur", {0, 0, -20}, true, true, true},
    {"RightLeg", "rtibia", {0, 0, -20}, true, false, false},
    {"RightFoot", "rfoot", {-90, 0, -20}, true, false, true},
    {"RightToeBase", "rtoes", {-90, 0, -20}, true, false, false},
    {"LowerBack", "lowerback", {0, 0, 0}, true, true, true},
    {"Spine", "upperback", {0, 0, 0}, true, true, true},
    {"Spine1", "thorax", {0, 0, 0}, true, true, true},
    {"Neck", "lowerneck", {0, 0, 0}, true, true, true},
    {"Neck1", "upperneck", {0, 0, 0}, true, true, true},
    {"Head", "head", {0, 0, 0}, true, true, true},
    {"LeftShoulder", "lclavicle", {0, 0, 0}, false, true, true},
    {"LeftArm", "lhumerus", {180, -30, -90}, true, true, true},
    {"LeftForeArm", "lradius", {180, -30, -90}, true, false, false},
    {"LeftHand", "lwrist", {0, 90, 90}, false, true, false},
    {"LeftFingerBase", "lhand", {0, 90, 90}, true, false, true},
    {"LFingers", "lfingers", {0, 90, 90}, true, false, false},
    {"LThumb", "lthumb", {-90, 45, 0}, true, false, true},
    {"RightShoulder", "rclavicle", {0, 0, 0}, false, true, true},
    {"RightArm", "rhumerus", {180, 30, 90}, true, true, true},
    {"RightForeArm", "rradius", {180, 30, 90}, true, false, false},
    {"RightHand", "rwrist", {0, -90, -90}, false, true, false},
    {"RightFingerBase", "rhand", {0, -90, -90}, true, false, true},
    {"RFingers", "rfingers", {0, -90, -90}, true, false, false},
    {"RThumb", "rthumb", {-90, -45, 0}, true, false, true},
};

const CmuBone* CmuBoneNamed(std::string_view name) {
  for (const CmuBone& bone : kCmuBones) {
    if (internal::EqualsIgnoreCase(name, bone.bvh_name) ||
        internal::EqualsIgnoreCase(name, bone.asf_name)) {
      return &bone;
    }
  }
  return nullptr;
}

bool Rotates(const BvhJoint& joint) {
  return std::any_of(joint.channels.begin(), joint.channels.end(), IsRotation);
}

// Version 1's columns of a BVH: each joint's channels in its part; the root's position channels
// are the translation, every rotation channel an angle to unwrap.
absl::StatusOr<BodyPartChannels> BvhChannelParts(const BvhSkeleton& skeleton,
                                                 const BodyPartMap& map) {
  BodyPartChannels parts;
  parts.channel_count = skeleton.channel_count();
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const BvhJoint& joint = skeleton.joints[j];
    if (joint.channels.empty()) continue;
    std::optional<BodyPart> part = j == 0 ? BodyPart::kTorso : map.Find(joint.name);
    if (!part.has_value()) {
      if (!Rotates(joint)) continue;
      return absl::InvalidArgumentError(
          absl::StrCat("joint '", joint.name,
                       "' has rotation channels but the body part map does not place "
                       "it (map it to a part or to ignored)"));
    }
    if (*part == BodyPart::kIgnored) continue;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const int column = skeleton.channel_offset[j] + static_cast<int>(c);
      parts.columns[static_cast<int>(*part)].push_back(column);
      if (IsRotation(joint.channels[c])) {
        parts.rotation_columns.push_back(column);
      } else if (j == 0) {
        parts.root_translation_columns.push_back(column);
      }
    }
  }
  for (int p = 0; p < kBodyPartCount; ++p) {
    if (parts.columns[p].empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("body part '", std::string(BodyPartName(static_cast<BodyPart>(p))),
                       "' has no channel in the skeleton"));
    }
  }
  return parts;
}

CmuChannelConversion CmuConversionOf(const BvhSkeleton& skeleton) {
  CmuChannelConversion conversion;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const BvhJoint& joint = skeleton.joints[j];
    if (!Rotates(joint)) continue;
    const CmuBone& bone = *CmuBoneNamed(joint.name);
    CmuChannelConversion::Joint converted;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      if (!IsRotation(joint.channels[c])) continue;
      const int column = skeleton.channel_offset[j] + static_cast<int>(c);
      converted.axis[converted.count] = AxisOf(joint.channels[c]);
      converted.column[converted.count] = column;
      converted.column_of_axis[AxisOf(joint.channels[c])] = column;
      ++converted.count;
    }
    converted.dof = {bone.rx, bone.ry, bone.rz};
    converted.bone_axes = EulerRotation(
        "XYZ", Eigen::Vector3d(bone.axis[0], bone.axis[1], bone.axis[2]) * kRadiansPerDegree);
    conversion.joints.push_back(converted);
  }
  return conversion;
}

}  // namespace

bool IsCmuBvhRig(const BvhSkeleton& skeleton) {
  int rotating = 0;
  for (const BvhJoint& joint : skeleton.joints) {
    if (!Rotates(joint)) continue;
    if (CmuBoneNamed(joint.name) == nullptr) return false;
    ++rotating;
  }
  return rotating == static_cast<int>(std::size(kCmuBones));
}

absl::StatusOr<FeatureLayout> FeatureLayoutOf(const Skeleton& skeleton, const BodyPartMap& map) {
  FeatureLayout layout;
  MOTIONQ_ASSIGN_OR_RETURN(layout.channels, ResolveBodyParts(skeleton, map));
  layout.rig = RigFeatureLayoutOf(skeleton, map);
  return layout;
}

absl::StatusOr<FeatureLayout> FeatureLayoutOf(const BvhSkeleton& skeleton, const BodyPartMap& map) {
  FeatureLayout layout;
  MOTIONQ_ASSIGN_OR_RETURN(layout.channels, BvhChannelParts(skeleton, map));
  if (IsCmuBvhRig(skeleton)) layout.cmu = CmuConversionOf(skeleton);
  layout.rig = RigFeatureLayoutOf(skeleton, map);
  return layout;
}

Motion ChannelValuesOf(const Motion& motion, const FeatureLayout& layout) {
  if (!layout.cmu.has_value()) return motion;
  Motion out = motion;
  const double radians = motion.angle_unit == AngleUnit::kDegrees ? kRadiansPerDegree : 1.0;
  const int frames = motion.frame_count();
  const std::vector<CmuChannelConversion::Joint>& joints = layout.cmu->joints;
  // Euler angles have two solutions (a, b, c) and (a + pi, pi - b, c + pi), each up to whole
  // turns; an AMC follows one continuously. Each frame takes the one nearest the previous frame's
  // angles. The first frame takes the one nearest the BVH's own values where the bone's axes are
  // the world's (then they are the AMC's, as for CMU's root and spine), else the one with b in
  // [-pi/2, pi/2], which keeps the angles of the dofs a bone lacks at 0.
  std::vector<Eigen::Vector3d> previous(joints.size());
  for (int f = 0; f < frames; ++f) {
    const std::size_t row = static_cast<std::size_t>(f) * motion.channel_count;
    const double* in = motion.values.data() + row;
    double* values = out.values.data() + row;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const CmuChannelConversion::Joint& joint = joints[k];
      Eigen::Quaterniond world = Eigen::Quaterniond::Identity();
      for (int i = 0; i < joint.count; ++i) {
        world *= Eigen::Quaterniond(
            Eigen::AngleAxisd(in[joint.column[i]] * radians, Eigen::Vector3d::Unit(joint.axis[i])));
      }
      const bool world_axes = joint.bone_axes.coeffs() == Eigen::Quaterniond::Identity().coeffs();
      if (f == 0 && world_axes) {
        previous[k].setZero();
        for (int i = 0; i < joint.count; ++i) {
          previous[k][joint.axis[i]] = in[joint.column[i]] * radians;
        }
      }
      // The bone's own rotation as XYZ Euler angles: R = Rz(c) Ry(b) Rx(a).
      const Eigen::Matrix3d r =
          (joint.bone_axes.conjugate() * world * joint.bone_axes).toRotationMatrix();
      const Eigen::Vector3d first(std::atan2(r(2, 1), r(2, 2)),
                                  std::asin(std::clamp(-r(2, 0), -1.0, 1.0)),
                                  std::atan2(r(1, 0), r(0, 0)));
      const Eigen::Vector3d second(first[0] + std::numbers::pi, std::numbers::pi - first[1],
                                   first[2] + std::numbers::pi);
      const auto nearest = [&](Eigen::Vector3d angles) {
        for (int a = 0; a < 3; ++a) {
          angles[a] += 2 * std::numbers::pi *
                       std::round((previous[k][a] - angles[a]) / (2 * std::numbers::pi));
        }
        return angles;
      };
      if (f == 0 && !world_axes) previous[k] = first;
      const Eigen::Vector3d one = nearest(first), other = nearest(second);
      previous[k] =
          (one - previous[k]).squaredNorm() <= (other - previous[k]).squaredNorm() ? one : other;
      for (int a = 0; a < 3; ++a) {
        const int column = joint.column_of_axis[a];
        if (column >= 0) values[column] = joint.dof[a] ? previous[k][a] / radians : 0.0;
      }
    }
  }
  return out;
}

absl::StatusOr<FeatureMatrix> ExtractFeatures(const Motion& motion, const FeatureLayout& layout,
                                              const FeatureConfig& config) {
  MOTIONQ_RETURN_IF_ERROR(ValidateFeatureConfig(config));
  if (config.version == kJointRotationFeatures) {
    if (!layout.rig.ok()) return layout.rig.status();
    return ExtractRigFeatures(motion, *layout.rig, config);
  }
  if (!layout.cmu.has_value()) return ExtractFeatures(motion, layout.channels, config);
  return ExtractFeatures(ChannelValuesOf(motion, layout), layout.channels, config);
}

}  // namespace motionq
