// Which body part (torso, arms, legs) each segment of a skeleton belongs to.
//
// A BodyPartMap is data: a table from segment name (case-insensitive) to a part, so a skeleton
// other than CMU's can bring its own table. Resolving a map against a Skeleton yields the frame
// columns of each part. A segment that has dofs and is not in the map is an error (so a new
// skeleton cannot silently lose channels); a segment the map marks kIgnored is skipped.
// BodyPartMap and BodyPartChannels are plain values, safe to share between threads for reading.
#ifndef MOTIONQ_CORE_BODY_PARTS_H_
#define MOTIONQ_CORE_BODY_PARTS_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/skeleton.h"

namespace motionq {

enum class BodyPart : std::uint8_t { kTorso = 0, kArms = 1, kLegs = 2, kIgnored = 3 };
inline constexpr int kBodyPartCount = 3;  // torso, arms, legs (kIgnored is not a part)

// "torso", "arms", "legs", "ignored".
std::string_view BodyPartName(BodyPart part);

class BodyPartMap {
 public:
  struct Entry {
    std::string segment;
    BodyPart part = BodyPart::kIgnored;
  };

  // Fails with InvalidArgument on an empty or duplicate (case-insensitive) segment name.
  static absl::StatusOr<BodyPartMap> Create(std::vector<Entry> entries);

  // The part of `segment` (case-insensitive), or nullopt when the map does not place it.
  std::optional<BodyPart> Find(std::string_view segment) const;
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  explicit BodyPartMap(std::vector<Entry> entries) : entries_(std::move(entries)) {}
  std::vector<Entry> entries_;
};

// The paper's split of the 29 CMU segments: torso = root, lowerback, upperback, thorax,
// lowerneck, upperneck, head; arms = l/r clavicle, humerus, radius, wrist, hand, fingers, thumb;
// legs = l/r femur, tibia, foot, toes. On CMU skeletons: 24 / 24 / 14 channels.
const BodyPartMap& CmuBodyPartMap();

// Frame columns (indices into Skeleton::channels) per part, in channel order.
struct BodyPartChannels {
  std::array<std::vector<int>, kBodyPartCount> columns;  // indexed by BodyPart
  std::vector<int> root_translation_columns;  // root tx/ty/tz columns (a subset of torso's)
  std::vector<int> rotation_columns;          // every rx/ry/rz column placed in a part
  int channel_count = 0;                      // Skeleton::channel_count() it was resolved for
};

// Fails with InvalidArgument naming the segment when a segment with dofs is not in `map`, and
// when a part ends up with no channel at all.
absl::StatusOr<BodyPartChannels> ResolveBodyParts(const Skeleton& skeleton, const BodyPartMap& map);

}  // namespace motionq

#endif  // MOTIONQ_CORE_BODY_PARTS_H_
