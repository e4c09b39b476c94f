// An Acclaim (ASF) skeleton: bones, hierarchy and the channel layout an AMC frame fills.
//
// A Skeleton is a plain value: copyable, immutable after the reader builds it, and safe to
// share between threads for reading.
#ifndef MOTIONQ_CORE_SKELETON_H_
#define MOTIONQ_CORE_SKELETON_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace motionq {

// One degree of freedom of a segment, in ASF spelling: rx ry rz tx ty tz l.
enum class Dof : std::uint8_t { kRx, kRy, kRz, kTx, kTy, kTz, kLength };

std::string_view DofName(Dof dof);

enum class AngleUnit : std::uint8_t { kDegrees, kRadians };

struct Units {
  double mass = 1.0;
  double length = 1.0;
  AngleUnit angle = AngleUnit::kDegrees;
};

// A segment is the root or a bone. Segment 0 is always the root.
struct Segment {
  std::string name;  // as written in the ASF; matched case-insensitively
  int id = 0;        // the ASF bone id; 0 for the root
  std::array<double, 3> direction{};
  double length = 0.0;
  std::array<double, 3> axis{};                   // degrees or radians per Units::angle
  std::string axis_order;                         // e.g. "XYZ"
  std::vector<Dof> dofs;                          // in the order AMC values appear
  std::vector<std::pair<double, double>> limits;  // one (min, max) per dof, or empty
  int parent = -1;                                // segment index; -1 for the root
  std::vector<int> children;                      // segment indices
};

// One column of a frame matrix: which segment and which dof it holds.
struct Channel {
  int segment = 0;
  Dof dof = Dof::kRx;
};

struct Skeleton {
  std::string version;
  std::string name;
  Units units;
  std::string documentation;
  // Root: the order of its 6 AMC values (e.g. TX TY TZ RX RY RZ), its rotation axis order,
  // and its rest position and orientation.
  std::string root_axis_order;
  std::array<double, 3> root_position{};
  std::array<double, 3> root_orientation{};

  std::vector<Segment> segments;  // segments[0] is the root
  // Column layout of a frame: segments in hierarchy order (root first, then the order bones
  // appear in :bonedata), each contributing its dofs. 62 channels for CMU skeletons.
  std::vector<Channel> channels;
  // channel_offset[s] is the first column of segment s; a segment without dofs has
  // channel_offset[s] == channel_offset[s + 1]. Size segments.size() + 1.
  std::vector<int> channel_offset;

  // Index of the segment named `name` (case-insensitive), or nullopt.
  std::optional<int> FindSegment(std::string_view name) const;
  int channel_count() const { return static_cast<int>(channels.size()); }
};

}  // namespace motionq

#endif  // MOTIONQ_CORE_SKELETON_H_
