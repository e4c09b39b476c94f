#include "client/progress_bar.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace motionq::client {
namespace {

constexpr int kBarWidth = 24;
// Erase from the cursor to the end of the line.
constexpr absl::string_view kClearLine = "\r\x1b[K";

}  // namespace

ProgressBar::ProgressBar(std::ostream& out, bool interactive, int total_items, uint64_t total_bytes,
                         std::function<absl::Time()> now)
    : out_(out),
      interactive_(interactive),
      total_items_(total_items),
      total_bytes_(total_bytes),
      now_(std::move(now)),
      start_(now_()) {
  if (interactive_) Redraw();
}

void ProgressBar::Advance(uint64_t frames, uint64_t bytes, absl::string_view line, bool important) {
  ++done_items_;
  done_frames_ += frames;
  done_bytes_ += bytes;
  if (interactive_) {
    if (important) out_ << kClearLine << line << '\n';
    Redraw();
  } else {
    out_ << '[' << done_items_ << '/' << total_items_ << "] " << line << '\n';
  }
  out_.flush();
}

void ProgressBar::Finish() {
  if (interactive_) out_ << kClearLine << std::flush;
}

std::string ProgressBar::Summary() const {
  const double seconds = absl::ToDoubleSeconds(elapsed());
  std::string text =
      absl::StrFormat("%d/%d clips  %d frames", done_items_, total_items_, done_frames_);
  if (seconds > 0) absl::StrAppendFormat(&text, "  %.0f frames/s", done_frames_ / seconds);
  if (done_items_ < total_items_) {
    if (done_bytes_ > 0 && total_bytes_ >= done_bytes_) {
      const double left = seconds * static_cast<double>(total_bytes_ - done_bytes_) /
                          static_cast<double>(done_bytes_);
      absl::StrAppend(&text, "  ETA ", FormatClockDuration(absl::Seconds(left)));
    } else {
      absl::StrAppend(&text, "  ETA --:--");
    }
  }
  return text;
}

void ProgressBar::Redraw() {
  const int filled =
      total_items_ > 0 ? std::min(kBarWidth, kBarWidth * done_items_ / total_items_) : kBarWidth;
  out_ << kClearLine << '[' << std::string(filled, '#') << std::string(kBarWidth - filled, '.')
       << "] " << Summary() << std::flush;
}

std::string FormatClockDuration(absl::Duration duration) {
  const int64_t total = std::max<int64_t>(0, absl::ToInt64Seconds(duration + absl::Seconds(0.5)));
  const int64_t hours = total / 3600, minutes = total / 60 % 60, seconds = total % 60;
  if (hours > 0) return absl::StrFormat("%d:%02d:%02d", hours, minutes, seconds);
  return absl::StrFormat("%d:%02d", minutes, seconds);
}

}  // namespace motionq::client
