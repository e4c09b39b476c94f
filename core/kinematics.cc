#include "core/kinematics.h"

#include <algorithm>
#include <array>
#include <numbers>
#include <optional>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace motionq {
namespace {

// Axis indices (0 = X) in the order the rotations apply; nullopt unless a permutation of XYZ.
// An empty order means XYZ, as in an ASF without an axis order.
std::optional<std::array<int, 3>> ParseAxisOrder(const std::string& order) {
  if (order.empty()) return std::array<int, 3>{0, 1, 2};
  if (order.size() != 3) return std::nullopt;
  std::array<int, 3> axes{};
  for (int i = 0; i < 3; ++i) {
    const char c = static_cast<char>(order[i] | 0x20);  // ASCII lower case
    if (c < 'x' || c > 'z') return std::nullopt;
    axes[i] = c - 'x';
  }
  if (axes[0] == axes[1] || axes[1] == axes[2] || axes[0] == axes[2]) return std::nullopt;
  return axes;
}

Eigen::Quaterniond AxisRotation(int axis, double radians) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)));
}

Eigen::Quaterniond Compose(const std::array<int, 3>& order, const Eigen::Vector3d& angles) {
  // The first axis applies first, so it stands rightmost.
  return AxisRotation(order[2], angles[order[2]]) * AxisRotation(order[1], angles[order[1]]) *
         AxisRotation(order[0], angles[order[0]]);
}

double RadiansPer(AngleUnit unit) {
  return unit == AngleUnit::kDegrees ? std::numbers::pi / 180.0 : 1.0;
}

Eigen::Vector3d ToVector(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

absl::Status BadOrder(const std::string& what, const std::string& order) {
  return absl::InvalidArgumentError(
      absl::StrCat(what, ": axis order '", order, "' is not a permutation of XYZ"));
}

// One ASF segment's rotation as the rig needs it: its rest frame C, the axis order, and the
// frame columns of its rx, ry, rz dofs (-1 where it has none).
struct SegmentRotation {
  Eigen::Quaterniond axis = Eigen::Quaterniond::Identity();
  std::array<int, 3> order{0, 1, 2};
  std::array<int, 3> column{-1, -1, -1};
  std::array<int, 3> translation_column{-1, -1, -1};
};

// Every joint at rest in every frame of `motion`: no rotation, the rest offsets as translations
// and the root at `root_position`.
RigMotion RestMotion(const Rig& rig, const Motion& motion, const Eigen::Vector3d& root_position) {
  RigMotion out;
  out.fps = motion.fps;
  out.frame_count = motion.frame_count();
  out.joint_count = rig.joint_count();
  const std::size_t cells = static_cast<std::size_t>(out.frame_count) * out.joint_count;
  out.local_rotation.assign(cells, Eigen::Quaterniond::Identity());
  out.local_translation.resize(cells);
  for (std::size_t cell = 0; cell < cells; ++cell) {
    const RigJoint& joint = rig.joints[cell % out.joint_count];
    out.local_translation[cell] = joint.parent < 0 ? root_position : joint.offset;
  }
  return out;
}

}  // namespace

Eigen::Quaterniond EulerRotation(const std::string& order, const Eigen::Vector3d& angles) {
  const std::optional<std::array<int, 3>> axes = ParseAxisOrder(order);
  return axes.has_value() ? Compose(*axes, angles) : Eigen::Quaterniond::Identity();
}

absl::StatusOr<Rig> RigOf(const Skeleton& skeleton) {
  const int segments = static_cast<int>(skeleton.segments.size());
  if (segments == 0) return absl::InvalidArgumentError("the skeleton has no segments");
  if (!ParseAxisOrder(skeleton.root_axis_order)) {
    return BadOrder("root", skeleton.root_axis_order);
  }
  for (const Segment& segment : skeleton.segments) {
    if (!ParseAxisOrder(segment.axis_order)) return BadOrder(segment.name, segment.axis_order);
  }
  Rig rig;
  // Depth first from the root; each entry: segment, parent joint, offset from it.
  std::vector<std::pair<int, int>> stack = {{0, -1}};
  std::vector<char> placed(segments, 0);
  while (!stack.empty()) {
    const auto [s, parent] = stack.back();
    stack.pop_back();
    if (s < 0 || s >= segments || placed[s]) {
      return absl::InvalidArgumentError(
          absl::StrCat("the skeleton's hierarchy is not a tree (segment index ", s,
                       " reached twice or out of "
                       "range)"));
    }
    placed[s] = 1;
    const Segment& segment = skeleton.segments[s];
    RigJoint joint;
    joint.name = segment.name;
    joint.parent = parent;
    joint.source = s;
    if (parent >= 0) {
      const Segment& parent_segment = skeleton.segments[rig.joints[parent].source];
      joint.offset = ToVector(parent_segment.direction) * parent_segment.length;
    }
    joint.rotates = std::any_of(segment.dofs.begin(), segment.dofs.end(), [](Dof dof) {
      return dof == Dof::kRx || dof == Dof::kRy || dof == Dof::kRz;
    });
    const int index = rig.joint_count();
    rig.joints.push_back(std::move(joint));
    if (segment.children.empty() && s != 0) {
      RigJoint tip;
      tip.name = segment.name + " end";
      tip.parent = index;
      tip.offset = ToVector(segment.direction) * segment.length;
      tip.end = true;
      rig.joints.push_back(std::move(tip));
    }
    for (auto child = segment.children.rbegin(); child != segment.children.rend(); ++child) {
      stack.emplace_back(*child, index);
    }
  }
  for (int s = 0; s < segments; ++s) {
    if (!placed[s]) {
      return absl::InvalidArgumentError(
          absl::StrCat("segment '", skeleton.segments[s].name, "' is not connected to the root"));
    }
  }
  return rig;
}

absl::StatusOr<Rig> RigOf(const BvhSkeleton& skeleton) {
  if (skeleton.joints.empty()) return absl::InvalidArgumentError("the skeleton has no joints");
  Rig rig;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const BvhJoint& source = skeleton.joints[j];
    if ((j == 0) != (source.parent < 0) || source.parent >= static_cast<int>(j)) {
      return absl::InvalidArgumentError(
          absl::StrCat("joint '", source.name, "' does not follow its parent"));
    }
    RigJoint joint;
    joint.name = source.name;
    joint.parent = source.parent;
    joint.offset = ToVector(source.offset);
    joint.source = static_cast<int>(j);
    joint.end = source.end_site;
    joint.rotates = std::any_of(source.channels.begin(), source.channels.end(), IsRotation);
    rig.joints.push_back(std::move(joint));
  }
  return rig;
}

absl::StatusOr<RigMotion> PoseOf(const Skeleton& skeleton, const Rig& rig, const Motion& motion) {
  if (motion.channel_count != skeleton.channel_count()) {
    return absl::InvalidArgumentError(absl::StrCat("the motion has ", motion.channel_count,
                                                   " channels, the skeleton ",
                                                   skeleton.channel_count()));
  }
  const double axis_radians = RadiansPer(skeleton.units.angle);
  const double motion_radians = RadiansPer(motion.angle_unit);
  std::vector<SegmentRotation> rotation(rig.joints.size());
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const RigJoint& joint = rig.joints[j];
    if (joint.end) continue;
    const int s = joint.source;
    const Segment& segment = skeleton.segments[s];
    SegmentRotation& r = rotation[j];
    const bool root = s == 0;
    r.order = *ParseAxisOrder(root ? skeleton.root_axis_order : segment.axis_order);
    const Eigen::Vector3d axis_angles =
        ToVector(root ? skeleton.root_orientation : segment.axis) * axis_radians;
    r.axis = Compose(r.order, axis_angles);
    for (std::size_t d = 0; d < segment.dofs.size(); ++d) {
      const int column = skeleton.channel_offset[s] + static_cast<int>(d);
      switch (segment.dofs[d]) {
        case Dof::kRx:
        case Dof::kRy:
        case Dof::kRz:
          r.column[static_cast<int>(segment.dofs[d]) - static_cast<int>(Dof::kRx)] = column;
          break;
        case Dof::kTx:
        case Dof::kTy:
        case Dof::kTz:
          // Only the root's translation moves a joint; a bone's would change its length.
          if (root) {
            r.translation_column[static_cast<int>(segment.dofs[d]) - static_cast<int>(Dof::kTx)] =
                column;
          }
          break;
        case Dof::kLength:
          break;
      }
    }
  }
  RigMotion out = RestMotion(rig, motion, ToVector(skeleton.root_position));
  for (int f = 0; f < out.frame_count; ++f) {
    const double* row = motion.values.data() + static_cast<std::size_t>(f) * motion.channel_count;
    for (int j = 0; j < out.joint_count; ++j) {
      const RigJoint& joint = rig.joints[j];
      if (joint.end) continue;
      const std::size_t cell = static_cast<std::size_t>(f) * out.joint_count + j;
      const SegmentRotation& r = rotation[j];
      for (int a = 0; a < 3; ++a) {
        if (r.translation_column[a] >= 0) {
          out.local_translation[cell][a] = row[r.translation_column[a]];
        }
      }
      if (!joint.rotates) continue;
      Eigen::Vector3d angles = Eigen::Vector3d::Zero();
      for (int a = 0; a < 3; ++a) {
        if (r.column[a] >= 0) angles[a] = row[r.column[a]] * motion_radians;
      }
      out.local_rotation[cell] = r.axis * Compose(r.order, angles) * r.axis.conjugate();
    }
  }
  return out;
}

absl::StatusOr<RigMotion> PoseOf(const BvhSkeleton& skeleton, const Rig& rig,
                                 const Motion& motion) {
  if (motion.channel_count != skeleton.channel_count() ||
      rig.joint_count() != static_cast<int>(skeleton.joints.size())) {
    return absl::InvalidArgumentError(absl::StrCat("the motion has ", motion.channel_count,
                                                   " channels, the skeleton ",
                                                   skeleton.channel_count()));
  }
  const double radians = RadiansPer(motion.angle_unit);
  RigMotion out = RestMotion(rig, motion, rig.joints[0].offset);
  for (int f = 0; f < out.frame_count; ++f) {
    const double* row = motion.values.data() + static_cast<std::size_t>(f) * motion.channel_count;
    for (int j = 0; j < out.joint_count; ++j) {
      const std::size_t cell = static_cast<std::size_t>(f) * out.joint_count + j;
      const double* value = row + skeleton.channel_offset[j];
      for (BvhChannel channel : skeleton.joints[j].channels) {
        if (IsRotation(channel)) {
          out.local_rotation[cell] *= AxisRotation(AxisOf(channel), *value * radians);
        } else {
          out.local_translation[cell][AxisOf(channel)] = *value;
        }
        ++value;
      }
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> JointPositions(const Rig& rig, const RigMotion& motion) {
  const int joints = rig.joint_count();
  std::vector<Eigen::Vector3d> positions(static_cast<std::size_t>(motion.frame_count) * joints);
  std::vector<Eigen::Quaterniond> global(joints);
  for (int f = 0; f < motion.frame_count; ++f) {
    Eigen::Vector3d* p = positions.data() + static_cast<std::size_t>(f) * joints;
    for (int j = 0; j < joints; ++j) {
      const int parent = rig.joints[j].parent;
      if (parent < 0) {
        p[j] = motion.translation(f, j);
        global[j] = motion.rotation(f, j);
      } else {
        p[j] = p[parent] + global[parent] * motion.translation(f, j);
        global[j] = global[parent] * motion.rotation(f, j);
      }
    }
  }
  return positions;
}

}  // namespace motionq
