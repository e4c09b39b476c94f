#include "client/progress_bar.h"

#include <gtest/gtest.h>

#include <sstream>

namespace motionq::client {
namespace {

class FakeClock {
 public:
  absl::Time Now() const { return now_; }
  void Advance(absl::Duration d) { now_ += d; }

 private:
  absl::Time now_ = absl::FromUnixSeconds(1000);
};

TEST(ProgressBarTest, PlainModePrintsOneNumberedLinePerItemWithoutControlCharacters) {
  FakeClock clock;
  std::ostringstream out;
  ProgressBar bar(out, /*interactive=*/false, 3, 300, [&] { return clock.Now(); });
  clock.Advance(absl::Seconds(1));
  bar.Advance(120, 100, "ok a.amc", false);
  bar.Advance(0, 100, "FAILED b.amc", true);
  bar.Finish();
  EXPECT_EQ(out.str(), "[1/3] ok a.amc\n[2/3] FAILED b.amc\n");
}

TEST(ProgressBarTest, SummaryHasClipsFramesRateAndEtaFromBytes) {
  FakeClock clock;
  std::ostringstream out;
  ProgressBar bar(out, false, 4, 1000, [&] { return clock.Now(); });
  EXPECT_EQ(bar.Summary(), "0/4 clips  0 frames  ETA --:--");
  clock.Advance(absl::Seconds(10));
  bar.Advance(600, 250, "ok", false);
  // A quarter of the bytes took 10 s: three quarters are left, 30 s.
  EXPECT_EQ(bar.Summary(), "1/4 clips  600 frames  60 frames/s  ETA 0:30");
  bar.Advance(600, 750, "ok", false);
  EXPECT_EQ(bar.Summary(), "2/4 clips  1200 frames  120 frames/s  ETA 0:00");
}

TEST(ProgressBarTest, InteractiveModeRedrawsOneLineAndPrintsOnlyImportantLines) {
  FakeClock clock;
  std::ostringstream out;
  ProgressBar bar(out, /*interactive=*/true, 2, 200, [&] { return clock.Now(); });
  clock.Advance(absl::Seconds(2));
  bar.Advance(100, 100, "ok a.amc", false);
  bar.Advance(0, 100, "FAILED b.amc: bad", true);
  bar.Finish();
  const std::string text = out.str();
  EXPECT_EQ(text.find("ok a.amc"), std::string::npos);
  EXPECT_NE(text.find("\r\x1b[KFAILED b.amc: bad\n"), std::string::npos);
  EXPECT_NE(text.find("[############............] 1/2 clips  100 frames  50 frames/s  ETA 0:02"),
            std::string::npos);
  EXPECT_NE(text.find("[########################] 2/2 clips"), std::string::npos);
  // Finish leaves the cursor on an erased line.
  EXPECT_EQ(text.substr(text.size() - 4), "\r\x1b[K");
}

TEST(ProgressBarTest, FormatsClockDurations) {
  EXPECT_EQ(FormatClockDuration(absl::Seconds(0)), "0:00");
  EXPECT_EQ(FormatClockDuration(absl::Seconds(59.6)), "1:00");
  EXPECT_EQ(FormatClockDuration(absl::Seconds(3725)), "1:02:05");
  EXPECT_EQ(FormatClockDuration(absl::Seconds(-5)), "0:00");
}

}  // namespace
}  // namespace motionq::client
