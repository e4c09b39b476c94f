#include "core/rig_features.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/kinematics.h"
#include "util/status.h"

namespace motionq {
namespace {

using Joint = RigFeatureLayout::Joint;

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
// Root translation is expressed in 1/16 of the rest hip height: CMU's skeletons stand 14.5 to
// 17.5 ASF units at the hip (16.2 on average), so on them the unit stays about the ASF's, the
// unit version 1 was evaluated with.
constexpr double kTranslationUnitsPerHipHeight = 16;

// Axis indices (0 = X) in the order rotations apply, for an ASF order string (empty = XYZ).
std::array<int, 3> AxesOf(const std::string& order) {
  if (order.size() != 3) return {0, 1, 2};
  return {(order[0] | 0x20) - 'x', (order[1] | 0x20) - 'x', (order[2] | 0x20) - 'x'};
}

// An ASF segment's rotation dofs as a layout joint: R = product over the axis order, the first
// axis applied first (rightmost), dofs the segment lacks left out.
Joint AsfJoint(const Skeleton& skeleton, int s, BodyPart part) {
  const Segment& segment = skeleton.segments[s];
  std::array<int, 3> column{-1, -1, -1};
  for (std::size_t d = 0; d < segment.dofs.size(); ++d) {
    const int axis = static_cast<int>(segment.dofs[d]) - static_cast<int>(Dof::kRx);
    if (axis >= 0 && axis < 3) column[axis] = skeleton.channel_offset[s] + static_cast<int>(d);
  }
  const std::array<int, 3> order = AxesOf(s == 0 ? skeleton.root_axis_order : segment.axis_order);
  Joint joint;
  joint.part = part;
  for (int i = 2; i >= 0; --i) {
    if (column[order[i]] < 0) continue;
    joint.axis[joint.count] = order[i];
    joint.column[joint.count] = column[order[i]];
    ++joint.count;
  }
  return joint;
}

Joint BvhJointOf(const BvhSkeleton& skeleton, int j, BodyPart part) {
  Joint joint;
  joint.part = part;
  const std::vector<BvhChannel>& channels = skeleton.joints[j].channels;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (!IsRotation(channels[c])) continue;
    joint.axis[joint.count] = AxisOf(channels[c]);
    joint.column[joint.count] = skeleton.channel_offset[j] + static_cast<int>(c);
    ++joint.count;
  }
  return joint;
}

// Up axis and hip height from the rest pose; `part_of` gives every rig joint's part (tips take
// their parent's).
absl::Status MeasureRestPose(const Rig& rig, const std::vector<Eigen::Vector3d>& rest,
                             const std::vector<BodyPart>& part_of, RigFeatureLayout& layout) {
  Eigen::Vector3d torso = Eigen::Vector3d::Zero(), legs = Eigen::Vector3d::Zero();
  int torso_count = 0, legs_count = 0;
  for (int j = 0; j < rig.joint_count(); ++j) {
    if (part_of[j] == BodyPart::kTorso) {
      torso += rest[j];
      ++torso_count;
    } else if (part_of[j] == BodyPart::kLegs) {
      legs += rest[j];
      ++legs_count;
    }
  }
  if (legs_count == 0) return absl::InvalidArgumentError("the rig has no leg joints");
  const Eigen::Vector3d rise = torso / torso_count - legs / legs_count;
  if (rise.norm() == 0) {
    return absl::InvalidArgumentError("the rig's rest pose has its torso where its legs are");
  }
  rise.cwiseAbs().maxCoeff(&layout.up_axis);
  layout.up_sign = rise[layout.up_axis] > 0 ? 1 : -1;
  double lowest = rest[0][layout.up_axis] * layout.up_sign;
  for (int j = 0; j < rig.joint_count(); ++j) {
    if (part_of[j] == BodyPart::kLegs) {
      lowest = std::min(lowest, rest[j][layout.up_axis] * layout.up_sign);
    }
  }
  const double hip_height = rest[0][layout.up_axis] * layout.up_sign - lowest;
  if (!(hip_height > 0) || !std::isfinite(hip_height)) {
    return absl::InvalidArgumentError(
        "the rig's rest pose has no hip height (its legs do not reach below the root)");
  }
  layout.length_scale = kTranslationUnitsPerHipHeight / hip_height;
  return absl::OkStatus();
}

absl::Status CheckParts(const RigFeatureLayout& layout) {
  bool has[kBodyPartCount] = {true, false, false};
  for (const Joint& joint : layout.joints) has[static_cast<int>(joint.part)] = true;
  for (int p = 1; p < kBodyPartCount; ++p) {
    if (!has[p]) {
      return absl::InvalidArgumentError(
          absl::StrCat("no rotating joint of the skeleton is in the ",
                       std::string(BodyPartName(static_cast<BodyPart>(p)))));
    }
  }
  return absl::OkStatus();
}

// Every rig joint's part (tips take their parent's, the root is the torso); each rotating joint
// placed in a part other than the root goes to layout.joints as make(source index, part).
template <typename MakeJoint>
absl::StatusOr<std::vector<BodyPart>> PlaceJoints(const Rig& rig, const BodyPartMap& map,
                                                  const char* noun, const char* dofs,
                                                  const MakeJoint& make, RigFeatureLayout& layout) {
  std::vector<BodyPart> part_of(rig.joints.size(), BodyPart::kIgnored);
  for (int j = 0; j < rig.joint_count(); ++j) {
    const RigJoint& joint = rig.joints[j];
    if (joint.end) {
      part_of[j] = part_of[joint.parent];
      continue;
    }
    std::optional<BodyPart> part = j == 0 ? BodyPart::kTorso : map.Find(joint.name);
    if (!part.has_value()) {
      if (!joint.rotates) continue;
      return absl::InvalidArgumentError(
          absl::StrCat(noun, " '", joint.name, "' has rotation ", dofs,
                       " but the body part map does not place it (map it to a part or to "
                       "ignored)"));
    }
    part_of[j] = *part;
    if (j == 0 || !joint.rotates || *part == BodyPart::kIgnored) continue;
    layout.joints.push_back(make(joint.source, *part));
  }
  return part_of;
}

// The rest pose: every frame value 0.
template <typename SkeletonType>
absl::StatusOr<std::vector<Eigen::Vector3d>> RestPositions(const SkeletonType& skeleton,
                                                           const Rig& rig) {
  Motion zero;
  zero.channel_count = skeleton.channel_count();
  zero.values.assign(static_cast<std::size_t>(zero.channel_count), 0.0);
  MOTIONQ_ASSIGN_OR_RETURN(RigMotion pose, PoseOf(skeleton, rig, zero));
  return JointPositions(rig, pose);
}

// Rotation vector (degrees) of `q`, the representative nearest `previous` among those of the
// same rotation (angle + 360 k about the same axis), so that a path through 180 degrees does not
// jump.
Eigen::Vector3d RotationVector(Eigen::Quaterniond q, const Eigen::Vector3d& previous) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-300) return Eigen::Vector3d::Zero();
  const double angle = 2 * std::atan2(s, q.w()) * kDegreesPerRadian;  // [0, 180]
  const Eigen::Vector3d axis = q.vec() / s;
  Eigen::Vector3d v = axis * angle;
  // Only a rotation near a half turn, or a previous vector beyond one, can have a nearer twin.
  const double along = previous.dot(axis);
  if (angle < 90 && std::abs(along) < 90) return v;
  const double turns = std::round((along - angle) / 360);
  if (turns != 0) {
    const Eigen::Vector3d lifted = axis * (angle + 360 * turns);
    if ((lifted - previous).squaredNorm() < (v - previous).squaredNorm()) v = lifted;
  }
  return v;
}

// q * (cos(h) + sin(h) e_axis), written out: q is multiplied once per channel, per joint and
// frame, which made Eigen's general product a fifth of version 2's time.
void RotateAbout(int axis, double half_angle, Eigen::Quaterniond& q) {
  const double c = std::cos(half_angle), s = std::sin(half_angle);
  const int next = (axis + 1) % 3, after = (axis + 2) % 3;
  const double w = q.w();
  Eigen::Vector3d v = q.vec();
  q.w() = w * c - s * v[axis];
  q.vec()[axis] = w * s + c * v[axis];
  // (v x e_axis) has +v[after] at `next` and -v[next] at `after`.
  q.vec()[next] = c * v[next] + s * v[after];
  q.vec()[after] = c * v[after] - s * v[next];
}

Eigen::Quaterniond JointRotation(const Joint& joint, const double* row, double radians) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int i = 0; i < joint.count; ++i) {
    RotateAbout(joint.axis[i], 0.5 * row[joint.column[i]] * radians, q);
  }
  if (joint.frame.coeffs() == Eigen::Quaterniond::Identity().coeffs()) return q;
  return joint.frame * q * joint.frame.conjugate();
}

// What both formats share: the rig, its rest pose and the joints' parts; `make_joint(source
// index, part)` reads a joint's channels, `place_root(layout)` the root's frame, translation
// columns and rest position.
template <typename SkeletonType, typename MakeJoint, typename PlaceRoot>
absl::StatusOr<RigFeatureLayout> LayoutOf(const SkeletonType& skeleton, const BodyPartMap& map,
                                          const char* noun, const char* dofs,
                                          const MakeJoint& make_joint,
                                          const PlaceRoot& place_root) {
  MOTIONQ_ASSIGN_OR_RETURN(Rig rig, RigOf(skeleton));
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<Eigen::Vector3d> rest, RestPositions(skeleton, rig));
  RigFeatureLayout layout;
  layout.channel_count = skeleton.channel_count();
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<BodyPart> part_of,
                           PlaceJoints(rig, map, noun, dofs, make_joint, layout));
  layout.root = make_joint(0, BodyPart::kTorso);
  place_root(layout);
  MOTIONQ_RETURN_IF_ERROR(CheckParts(layout));
  MOTIONQ_RETURN_IF_ERROR(MeasureRestPose(rig, rest, part_of, layout));
  return layout;
}

}  // namespace

absl::StatusOr<RigFeatureLayout> RigFeatureLayoutOf(const Skeleton& skeleton,
                                                    const BodyPartMap& map) {
  // A bone's rotation about its own axes, C left out: C R C^-1 has C times R's rotation vector,
  // which leaves the features alone (see the header).
  return LayoutOf(
      skeleton, map, "segment", "dofs",
      [&](int s, BodyPart part) { return AsfJoint(skeleton, s, part); },
      [&](RigFeatureLayout& layout) {
        const double axis_radians =
            skeleton.units.angle == AngleUnit::kDegrees ? std::numbers::pi / 180 : 1.0;
        layout.root.frame =
            EulerRotation(skeleton.root_axis_order, Eigen::Vector3d(skeleton.root_orientation[0],
                                                                    skeleton.root_orientation[1],
                                                                    skeleton.root_orientation[2]) *
                                                        axis_radians);
        const Segment& root = skeleton.segments[0];
        for (std::size_t d = 0; d < root.dofs.size(); ++d) {
          const int axis = static_cast<int>(root.dofs[d]) - static_cast<int>(Dof::kTx);
          if (axis >= 0 && axis < 3) layout.root_translation_column[axis] = static_cast<int>(d);
        }
        layout.root_rest_position = Eigen::Vector3d(
            skeleton.root_position[0], skeleton.root_position[1], skeleton.root_position[2]);
      });
}

absl::StatusOr<RigFeatureLayout> RigFeatureLayoutOf(const BvhSkeleton& skeleton,
                                                    const BodyPartMap& map) {
  return LayoutOf(
      skeleton, map, "joint", "channels",
      [&](int j, BodyPart part) { return BvhJointOf(skeleton, j, part); },
      [&](RigFeatureLayout& layout) {
        const std::vector<BvhChannel>& root_channels = skeleton.joints[0].channels;
        for (std::size_t c = 0; c < root_channels.size(); ++c) {
          if (!IsRotation(root_channels[c])) {
            layout.root_translation_column[AxisOf(root_channels[c])] = static_cast<int>(c);
          }
        }
        const std::array<double, 3>& offset = skeleton.joints[0].offset;
        layout.root_rest_position = Eigen::Vector3d(offset[0], offset[1], offset[2]);
      });
}

absl::StatusOr<RigFrames> RigFramesOf(const Motion& motion, const RigFeatureLayout& layout) {
  if (motion.channel_count != layout.channel_count) {
    return absl::InvalidArgumentError(absl::StrCat("motion has ", motion.channel_count,
                                                   " channels but the skeleton has ",
                                                   layout.channel_count));
  }
  const int frames = motion.frame_count();
  if (frames < 1) return absl::InvalidArgumentError("the motion has no frames");
  for (std::size_t i = 0; i < motion.values.size(); ++i) {
    if (!std::isfinite(motion.values[i])) {
      return absl::InvalidArgumentError(absl::StrCat("motion value at frame ",
                                                     i / motion.channel_count + 1, ", channel ",
                                                     i % motion.channel_count, " is not finite"));
    }
  }
  const double radians = motion.angle_unit == AngleUnit::kDegrees ? std::numbers::pi / 180 : 1.0;
  const double degrees = radians * kDegreesPerRadian;

  // Columns: torso (translation 3, heading 1, tilt 3, joints), arms, legs; 3 per joint.
  std::array<std::vector<int>, kBodyPartCount> part_joints;
  for (std::size_t k = 0; k < layout.joints.size(); ++k) {
    part_joints[static_cast<int>(layout.joints[k].part)].push_back(static_cast<int>(k));
  }
  std::vector<int> first_column(layout.joints.size());
  std::array<std::pair<int, int>, kBodyPartCount> part_span;  // [begin, end) columns
  int width = 7;
  for (int p = 0; p < kBodyPartCount; ++p) {
    part_span[p].first = p == 0 ? 0 : width;
    for (int k : part_joints[p]) {
      first_column[k] = width;
      width += 3;
    }
    part_span[p].second = width;
  }
  constexpr int kHeadingColumn = 3;

  RowMatrixXd out(frames, width);
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  up[layout.up_axis] = layout.up_sign;
  std::vector<Eigen::Vector3d> previous(layout.joints.size(), Eigen::Vector3d::Zero());
  Eigen::Vector3d previous_tilt = Eigen::Vector3d::Zero();
  for (int f = 0; f < frames; ++f) {
    const double* row = motion.values.data() + static_cast<std::size_t>(f) * motion.channel_count;
    for (int a = 0; a < 3; ++a) {
      const int column = layout.root_translation_column[a];
      out(f, a) = (column >= 0 ? row[column] : layout.root_rest_position[a]) * layout.length_scale;
    }
    // Heading: the twist of the root's rotation about the up axis; tilt: what remains.
    const Eigen::Quaterniond root = JointRotation(layout.root, row, radians);
    Eigen::Quaterniond twist(root.w(), 0, 0, 0);
    twist.vec() = up * root.vec().dot(up);
    const double twist_norm = twist.norm();
    if (twist_norm > 0) {
      twist.coeffs() /= twist_norm;
    } else {
      twist = Eigen::Quaterniond::Identity();
    }
    out(f, kHeadingColumn) = 2 * std::atan2(twist.vec().dot(up), twist.w()) * kDegreesPerRadian;
    previous_tilt = RotationVector(twist.conjugate() * root, previous_tilt);
    out.row(f).segment<3>(4) = previous_tilt;
    for (std::size_t k = 0; k < layout.joints.size(); ++k) {
      const Joint& joint = layout.joints[k];
      auto cells = out.row(f).segment<3>(first_column[k]);
      if (joint.count == 1 && joint.frame.coeffs() == Eigen::Quaterniond::Identity().coeffs()) {
        // About one axis: the rotation vector is the angle (unwrapped with the other angles).
        cells.setZero();
        cells[joint.axis[0]] = row[joint.column[0]] * degrees;
        continue;
      }
      previous[k] = RotationVector(JointRotation(joint, row, radians), previous[k]);
      cells = previous[k];
    }
  }

  // Keep the columns that are not zero throughout (and one per part at least); single-axis
  // joints and the heading are angles to unwrap, translation the root's.
  std::vector<char> angle(width, 0);
  angle[kHeadingColumn] = 1;
  for (std::size_t k = 0; k < layout.joints.size(); ++k) {
    if (layout.joints[k].count == 1) {
      for (int c = 0; c < 3; ++c) angle[first_column[k] + c] = 1;
    }
  }
  RigFrames result;
  std::vector<int> kept;
  for (int p = 0; p < kBodyPartCount; ++p) {
    for (int c = part_span[p].first; c < part_span[p].second; ++c) {
      const bool used = (out.col(c).array() != 0).any();
      if (!used && !(c + 1 == part_span[p].second && result.parts.columns[p].empty())) continue;
      const int index = static_cast<int>(kept.size());
      kept.push_back(c);
      result.parts.columns[p].push_back(index);
      if (c < 3) result.parts.root_translation_columns.push_back(index);
      if (angle[c]) result.parts.rotation_columns.push_back(index);
    }
  }
  result.frames.fps = motion.fps;
  result.frames.angle_unit = AngleUnit::kDegrees;
  result.frames.channel_count = static_cast<int>(kept.size());
  result.frames.values.resize(static_cast<std::size_t>(frames) * kept.size());
  for (int f = 0; f < frames; ++f) {
    double* dst = result.frames.values.data() + static_cast<std::size_t>(f) * kept.size();
    for (std::size_t c = 0; c < kept.size(); ++c) dst[c] = out(f, kept[c]);
  }
  result.parts.channel_count = result.frames.channel_count;
  return result;
}

absl::StatusOr<FeatureMatrix> ExtractRigFeatures(const Motion& motion,
                                                 const RigFeatureLayout& layout,
                                                 const FeatureConfig& config) {
  MOTIONQ_ASSIGN_OR_RETURN(RigFrames frames, RigFramesOf(motion, layout));
  return ExtractFeatures(frames.frames, frames.parts, config);
}

}  // namespace motionq
