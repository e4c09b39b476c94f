#include "engine/internal/segment_times.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace motionq::engine::internal {
namespace {

using ::testing::HasSubstr;

// 120 fps, 0.5 s windows (60 frames) every 0.125 s (15 frames): 1200 frames = 10 s, 77 windows.
ClipTiming TenSeconds() {
  absl::StatusOr<ClipTiming> timing = TimingOf(120, 1200, FeatureConfig{});
  EXPECT_TRUE(timing.ok()) << timing.status();
  EXPECT_EQ(timing->geometry.window_frames, 60);
  EXPECT_EQ(timing->geometry.stride_frames, 15);
  EXPECT_EQ(timing->geometry.window_count, 77);
  return *timing;
}

TEST(SegmentTimesTest, WindowsCoverTheirFrames) {
  const ClipTiming timing = TenSeconds();
  const FrameRange range = FramesOfWindows(timing, 8, 23);
  EXPECT_EQ(range.first_frame, 120);
  EXPECT_EQ(range.last_frame, 23 * 15 + 59);
  EXPECT_DOUBLE_EQ(range.start_seconds, 1.0);
  EXPECT_DOUBLE_EQ(range.end_seconds, (23 * 15 + 60) / 120.0);
  // The last window ends at the clip's last frame at most.
  EXPECT_EQ(FramesOfWindows(timing, 76, 76).last_frame, 1199);
}

TEST(SegmentTimesTest, RangeHoldsTheWindowsWhollyInsideIt) {
  const ClipTiming timing = TenSeconds();
  absl::StatusOr<WindowRange> whole = WindowsInRange(timing, 77, std::nullopt, std::nullopt, 3);
  ASSERT_TRUE(whole.ok()) << whole.status();
  EXPECT_EQ(whole->first, 0);
  EXPECT_EQ(whole->last, 76);
  // 1 s to 3 s: windows starting at frame 120 (window 8) up to ending by frame 360 (window 20).
  absl::StatusOr<WindowRange> part = WindowsInRange(timing, 77, 1.0, 3.0, 3);
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ(part->first, 8);
  EXPECT_EQ(part->last, 20);
  // Only one bound: from there to the end, or from the start to there.
  part = WindowsInRange(timing, 77, 9.0, std::nullopt, 3);
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ(part->first, 72);
  EXPECT_EQ(part->last, 76);
  part = WindowsInRange(timing, 77, std::nullopt, 0.5, 3);
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ(part->first, 0);
  EXPECT_EQ(part->last, 0);
}

TEST(SegmentTimesTest, BadRangesNameTheirBound) {
  const ClipTiming timing = TenSeconds();
  const auto error = [&](std::optional<double> from, std::optional<double> to) {
    absl::StatusOr<WindowRange> range = WindowsInRange(timing, 77, from, to, 3);
    EXPECT_EQ(range.status().code(), absl::StatusCode::kInvalidArgument);
    return std::string(range.status().message());
  };
  EXPECT_THAT(error(-1.0, 2.0), HasSubstr("from_seconds must be at least 0 s, not -1 s"));
  EXPECT_THAT(error(1.0, std::nan("")), HasSubstr("to_seconds must be at least 0 s"));
  EXPECT_THAT(error(3.0, 2.0), HasSubstr("to_seconds (2 s) must be after from_seconds (3 s)"));
  EXPECT_THAT(error(2.0, 2.0), HasSubstr("must be after"));
  EXPECT_THAT(error(1.0, 11.0), HasSubstr("to_seconds (11 s) is past the clip's end: clip 3 is "
                                          "10 s long"));
  EXPECT_THAT(error(12.0, std::nullopt), HasSubstr("from_seconds (12 s) is past the clip's end"));
  EXPECT_THAT(error(1.0, 1.25), HasSubstr("holds no whole window (a window is 0.5 s)"));
}

}  // namespace
}  // namespace motionq::engine::internal
