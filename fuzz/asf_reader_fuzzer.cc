// libFuzzer target for ParseAsf: any bytes must give a Skeleton or an error, never a crash,
// and an accepted skeleton must be internally consistent (the AMC reader and the body-part
// mapping index into it without further checks).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/asf_reader.h"

namespace {

void Check(bool condition) {
  if (!condition) std::abort();
}

void CheckConsistent(const motionq::Skeleton& skeleton) {
  const int segment_count = static_cast<int>(skeleton.segments.size());
  Check(segment_count >= 1);
  int dof_total = 0;
  for (int s = 0; s < segment_count; ++s) {
    const motionq::Segment& segment = skeleton.segments[s];
    Check(segment.limits.empty() || segment.limits.size() == segment.dofs.size());
    Check(segment.parent >= -1 && segment.parent < segment_count && segment.parent != s);
    for (int child : segment.children) Check(child > 0 && child < segment_count);
    dof_total += static_cast<int>(segment.dofs.size());
  }
  Check(skeleton.channel_count() == dof_total);
  Check(static_cast<int>(skeleton.channel_offset.size()) == segment_count + 1);
  for (int s = 0; s < segment_count; ++s) {
    Check(skeleton.channel_offset[s + 1] - skeleton.channel_offset[s] ==
          static_cast<int>(skeleton.segments[s].dofs.size()));
  }
  Check(skeleton.channel_offset[segment_count] == dof_total);
  for (const motionq::Channel& channel : skeleton.channels) {
    Check(channel.segment >= 0 && channel.segment < segment_count);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto skeleton = motionq::ParseAsf(text);
  if (skeleton.ok()) {
    CheckConsistent(*skeleton);
  } else {
    // Errors name where they happened; an empty message would be useless to the user.
    Check(!skeleton.status().message().empty());
  }
  return 0;
}
