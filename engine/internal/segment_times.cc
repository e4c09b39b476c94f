#include "engine/internal/segment_times.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "util/status.h"

namespace motionq::engine::internal {
namespace {

// Seconds converted to frames are compared with this slack, so that a time printed from a
// frame boundary (e.g. 1.3 s at 120 fps) names that boundary.
constexpr double kFrameSlack = 1e-6;

std::string Seconds(double seconds) { return absl::StrFormat("%g s", seconds); }

}  // namespace

absl::StatusOr<ClipTiming> TimingOf(double fps, std::int64_t frame_count,
                                    const FeatureConfig& config) {
  ClipTiming timing;
  timing.fps = fps;
  timing.frame_count = frame_count;
  MOTIONQ_ASSIGN_OR_RETURN(timing.geometry,
                           ComputeWindowGeometry(static_cast<int>(frame_count), fps, config));
  return timing;
}

FrameRange FramesOfWindows(const ClipTiming& timing, int first_window, int last_window) {
  const WindowGeometry& geometry = timing.geometry;
  FrameRange range;
  range.first_frame = static_cast<std::int64_t>(first_window) * geometry.stride_frames;
  range.last_frame = std::min<std::int64_t>(
      timing.frame_count - 1,
      static_cast<std::int64_t>(last_window) * geometry.stride_frames + geometry.window_frames - 1);
  range.start_seconds = range.first_frame / timing.fps;
  range.end_seconds = (range.last_frame + 1) / timing.fps;
  return range;
}

absl::StatusOr<WindowRange> WindowsInRange(const ClipTiming& timing, int window_count,
                                           std::optional<double> from_seconds,
                                           std::optional<double> to_seconds, std::int64_t clip_id) {
  if (!from_seconds && !to_seconds) return WindowRange{0, window_count - 1};
  const double duration = timing.frame_count / timing.fps;
  const std::string length = absl::StrCat("clip ", clip_id, " is ", Seconds(duration), " long");
  const double from = from_seconds.value_or(0);
  const double to = to_seconds.value_or(duration);
  if (!std::isfinite(from) || from < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("from_seconds must be at least 0 s, not ", Seconds(from)));
  }
  if (!std::isfinite(to) || to < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("to_seconds must be at least 0 s, not ", Seconds(to)));
  }
  if (from >= duration) {
    return absl::InvalidArgumentError(
        absl::StrCat("from_seconds (", Seconds(from), ") is past the clip's end: ", length));
  }
  if (to > duration + kFrameSlack) {
    return absl::InvalidArgumentError(
        absl::StrCat("to_seconds (", Seconds(to), ") is past the clip's end: ", length));
  }
  if (to <= from) {
    return absl::InvalidArgumentError(absl::StrCat(
        "to_seconds (", Seconds(to), ") must be after from_seconds (", Seconds(from), ")"));
  }
  const WindowGeometry& geometry = timing.geometry;
  const double stride = geometry.stride_frames;
  const int first =
      std::max(0, static_cast<int>(std::ceil(from * timing.fps / stride - kFrameSlack)));
  const int last = std::min(
      window_count - 1, static_cast<int>(std::floor(
                            (to * timing.fps - geometry.window_frames) / stride + kFrameSlack)));
  if (last < first) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the range from ", Seconds(from), " to ", Seconds(to), " of clip ", clip_id,
        " holds no whole window (a window is ", Seconds(geometry.window_frames / timing.fps), ")"));
  }
  return WindowRange{first, last};
}

}  // namespace motionq::engine::internal
