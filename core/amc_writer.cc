#include "core/amc_writer.h"

#include <charconv>

namespace motionq {
namespace {

void AppendNumber(std::string* out, double value) {
  char buffer[32];  // the shortest round-trip form of a double needs at most 24 characters
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, ec == std::errc() ? end : buffer);
}

}  // namespace

std::string WriteAmc(const Motion& motion, const Skeleton& skeleton) {
  const int columns = motion.channel_count;
  if (columns != skeleton.channel_count() ||
      skeleton.channel_offset.size() != skeleton.segments.size() + 1) {
    return {};
  }
  std::string out = "# written by motionq\n:FULLY-SPECIFIED\n";
  out += motion.angle_unit == AngleUnit::kRadians ? ":RADIANS\n" : ":DEGREES\n";
  const int frames = motion.frame_count();
  // About 13 bytes per value plus the segment names: reserve once for the whole clip.
  out.reserve(out.size() + static_cast<std::size_t>(frames) * (columns * 13 + 8 * 32));
  for (int frame = 0; frame < frames; ++frame) {
    const double* row = motion.values.data() + static_cast<std::size_t>(frame) * columns;
    out += std::to_string(frame + 1);
    out += '\n';
    for (std::size_t s = 0; s < skeleton.segments.size(); ++s) {
      const int first = skeleton.channel_offset[s];
      const int last = skeleton.channel_offset[s + 1];
      if (first == last) continue;
      out += skeleton.segments[s].name;
      for (int c = first; c < last; ++c) {
        out += ' ';
        AppendNumber(&out, row[c]);
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace motionq
