// Progress of a batch of uploads: clips done, frames read, frame rate and time left.
//
// Interactive mode (a terminal) keeps one status line at the bottom, redrawn in place with a
// bar, and prints only the lines marked important (failures) above it. Plain mode (a pipe or
// file) prints every line, prefixed with "[done/total]", and never uses control characters.
// The time left extrapolates from the bytes done so far, since a clip's frame count is only
// known once it is read. Not thread-safe; writes only to the stream given.
#ifndef MOTIONQ_CLIENT_PROGRESS_BAR_H_
#define MOTIONQ_CLIENT_PROGRESS_BAR_H_

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

#include "absl/strings/string_view.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace motionq::client {

class ProgressBar {
 public:
  ProgressBar(std::ostream& out, bool interactive, int total_items, uint64_t total_bytes,
              std::function<absl::Time()> now = absl::Now);

  // One item is done: `frames` were read from it, its file had `bytes`; `line` describes it.
  void Advance(uint64_t frames, uint64_t bytes, absl::string_view line, bool important);

  // Erases the status line in interactive mode; prints nothing in plain mode.
  void Finish();

  // "3/9 clips  1234 frames  456 frames/s  ETA 0:12", also used in the status line.
  std::string Summary() const;

  int done_items() const { return done_items_; }
  uint64_t done_frames() const { return done_frames_; }
  absl::Duration elapsed() const { return now_() - start_; }

 private:
  void Redraw();

  std::ostream& out_;
  const bool interactive_;
  const int total_items_;
  const uint64_t total_bytes_;
  std::function<absl::Time()> now_;
  const absl::Time start_;
  int done_items_ = 0;
  uint64_t done_frames_ = 0;
  uint64_t done_bytes_ = 0;
};

// "m:ss" or "h:mm:ss".
std::string FormatClockDuration(absl::Duration duration);

}  // namespace motionq::client

#endif  // MOTIONQ_CLIENT_PROGRESS_BAR_H_
