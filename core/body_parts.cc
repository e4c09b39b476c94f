#include "core/body_parts.h"

#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace motionq {

std::string_view BodyPartName(BodyPart part) {
  switch (part) {
    case BodyPart::kTorso:
      return "torso";
    case BodyPart::kArms:
      return "arms";
    case BodyPart::kLegs:
      return "legs";
    case BodyPart::kIgnored:
      return "ignored";
  }
  return "unknown";
}

absl::StatusOr<BodyPartMap> BodyPartMap::Create(std::vector<Entry> entries) {
  for (size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].segment.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("body part map entry ", i, " has an empty segment name"));
    }
    for (size_t j = 0; j < i; ++j) {
      if (absl::EqualsIgnoreCase(entries[i].segment, entries[j].segment)) {
        return absl::InvalidArgumentError(
            absl::StrCat("body part map names segment '", entries[i].segment, "' twice"));
      }
    }
  }
  return BodyPartMap(std::move(entries));
}

std::optional<BodyPart> BodyPartMap::Find(std::string_view segment) const {
  for (const Entry& entry : entries_) {
    if (absl::EqualsIgnoreCase(entry.segment, absl::string_view(segment.data(), segment.size())))
      return entry.part;
  }
  return std::nullopt;
}

const BodyPartMap& CmuBodyPartMap() {
  static const BodyPartMap* const kMap = [] {
    std::vector<BodyPartMap::Entry> entries;
    for (const char* name :
         {"root", "lowerback", "upperback", "thorax", "lowerneck", "upperneck", "head"}) {
      entries.push_back({name, BodyPart::kTorso});
    }
    for (const char* side : {"l", "r"}) {
      for (const char* name :
           {"clavicle", "humerus", "radius", "wrist", "hand", "fingers", "thumb"}) {
        entries.push_back({absl::StrCat(side, name), BodyPart::kArms});
      }
      for (const char* name : {"femur", "tibia", "foot", "toes"}) {
        entries.push_back({absl::StrCat(side, name), BodyPart::kLegs});
      }
    }
    return new BodyPartMap(*BodyPartMap::Create(std::move(entries)));
  }();
  return *kMap;
}

absl::StatusOr<BodyPartChannels> ResolveBodyParts(const Skeleton& skeleton,
                                                  const BodyPartMap& map) {
  BodyPartChannels result;
  result.channel_count = skeleton.channel_count();
  std::vector<BodyPart> segment_part(skeleton.segments.size(), BodyPart::kIgnored);
  for (size_t s = 0; s < skeleton.segments.size(); ++s) {
    const Segment& segment = skeleton.segments[s];
    std::optional<BodyPart> part = map.Find(segment.name);
    if (!part.has_value()) {
      if (segment.dofs.empty()) continue;
      return absl::InvalidArgumentError(absl::StrCat(
          "segment '", segment.name, "' has ", segment.dofs.size(),
          " dof(s) but the body part map does not place it (map it to a part or to ignored)"));
    }
    segment_part[s] = *part;
  }
  for (int c = 0; c < skeleton.channel_count(); ++c) {
    const Channel& channel = skeleton.channels[c];
    if (channel.segment < 0 || channel.segment >= static_cast<int>(segment_part.size())) {
      return absl::InvalidArgumentError(absl::StrCat("channel ", c, " refers to segment ",
                                                     channel.segment, " but the skeleton has ",
                                                     segment_part.size(), " segments"));
    }
    const BodyPart part = segment_part[channel.segment];
    if (part == BodyPart::kIgnored) continue;
    result.columns[static_cast<int>(part)].push_back(c);
    const bool translation =
        channel.dof == Dof::kTx || channel.dof == Dof::kTy || channel.dof == Dof::kTz;
    if (translation && channel.segment == 0) result.root_translation_columns.push_back(c);
    if (channel.dof == Dof::kRx || channel.dof == Dof::kRy || channel.dof == Dof::kRz) {
      result.rotation_columns.push_back(c);
    }
  }
  for (int p = 0; p < kBodyPartCount; ++p) {
    if (result.columns[p].empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("body part '", std::string(BodyPartName(static_cast<BodyPart>(p))),
                       "' has no channel in skeleton '", skeleton.name, "'"));
    }
  }
  return result;
}

}  // namespace motionq
