#include "core/skeleton.h"

#include "core/internal/text_scanner.h"

namespace motionq {

std::string_view DofName(Dof dof) {
  switch (dof) {
    case Dof::kRx:
      return "rx";
    case Dof::kRy:
      return "ry";
    case Dof::kRz:
      return "rz";
    case Dof::kTx:
      return "tx";
    case Dof::kTy:
      return "ty";
    case Dof::kTz:
      return "tz";
    case Dof::kLength:
      return "l";
  }
  return "?";
}

std::optional<int> Skeleton::FindSegment(std::string_view name) const {
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (internal::EqualsIgnoreCase(segments[i].name, name)) return static_cast<int>(i);
  }
  return std::nullopt;
}

}  // namespace motionq
