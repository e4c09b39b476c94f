// Where a segment search's windows lie in a clip's frames and seconds, and which windows a time
// range of a clip holds (core/window_features.h: window w covers frames [w S, w S + W)).
//
// Pure functions; thread-safe.
#ifndef MOTIONQ_ENGINE_INTERNAL_SEGMENT_TIMES_H_
#define MOTIONQ_ENGINE_INTERNAL_SEGMENT_TIMES_H_

#include <cstdint>
#include <optional>

#include "absl/status/statusor.h"
#include "core/window_features.h"

namespace motionq::engine::internal {

struct ClipTiming {
  double fps = 0;
  std::int64_t frame_count = 0;
  WindowGeometry geometry;
};

// The errors of ComputeWindowGeometry.
absl::StatusOr<ClipTiming> TimingOf(double fps, std::int64_t frame_count,
                                    const FeatureConfig& config);

struct FrameRange {
  std::int64_t first_frame = 0;
  std::int64_t last_frame = 0;  // inclusive
  double start_seconds = 0;     // start of the first frame
  double end_seconds = 0;       // end of the last frame
};

// The frames windows first..last cover.
FrameRange FramesOfWindows(const ClipTiming& timing, int first_window, int last_window);

struct WindowRange {
  int first = 0;
  int last = 0;  // inclusive
};

// The windows lying wholly inside [from_seconds, to_seconds) (unset: the clip's start, end),
// among the clip's `window_count`. INVALID_ARGUMENT, naming the bound and clip `clip_id`, for a
// negative or non-finite bound, an end not after the start, a bound past the clip's end, or a
// range shorter than a window.
absl::StatusOr<WindowRange> WindowsInRange(const ClipTiming& timing, int window_count,
                                           std::optional<double> from_seconds,
                                           std::optional<double> to_seconds, std::int64_t clip_id);

}  // namespace motionq::engine::internal

#endif  // MOTIONQ_ENGINE_INTERNAL_SEGMENT_TIMES_H_
