// Runs the built motionq-inspect binary and checks its output and exit status.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/testing/files.h"
#include "tests/testing/subprocess.h"
#include "tests/testing/temp_dir.h"

namespace motionq {
namespace {

using ::testing::HasSubstr;

// stdout and stderr together, for the checks that do not care which.
struct Result {
  int exit_code = -1;
  std::string output;
};

Result RunInspect(const std::vector<std::string>& arguments) {
  const testing::ProcessResult result = testing::RunBinary("motionq-inspect", arguments);
  return {result.exit_code, result.out + result.err};
}

std::string Data(const std::string& name) { return testing::TestDataPath(name); }

TEST(InspectMainTest, PrintsSkeletonChannelsFramesAndDuration) {
  Result result = RunInspect({"--asf", Data("07.asf"), "--amc", Data("07_01.amc")});
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("skeleton: VICON"));
  EXPECT_THAT(result.output, HasSubstr("segments: 31, channels: 62"));
  EXPECT_THAT(result.output, HasSubstr("  root         6 tx ty tz rx ry rz\n"));
  EXPECT_THAT(result.output, HasSubstr("  lfemur       3 rx ry rz\n"));
  EXPECT_THAT(result.output, HasSubstr("  lhipjoint    0\n"));
  EXPECT_THAT(result.output, HasSubstr("frames: 316\n"));
  EXPECT_THAT(result.output, HasSubstr("duration: 2.633 s\n"));
}

TEST(InspectMainTest, FrameRateChangesTheDuration) {
  Result result =
      RunInspect({"--asf=" + Data("09.asf"), "--amc=" + Data("09_01.amc"), "--fps", "60"});
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("frames: 148\nfps: 60\nduration: 2.467 s\n"));
}

TEST(InspectMainTest, SkeletonOnly) {
  Result result = RunInspect({"--asf", Data("16.asf")});
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("channels: 62"));
  EXPECT_THAT(result.output, ::testing::Not(HasSubstr("frames:")));
}

TEST(InspectMainTest, BadInputExitsOneWithTheReadersMessage) {
  testing::TempDir dir;
  const std::string path = dir.File("bad.amc");
  testing::WriteFileOrFail(path, ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 1 2 3 4 5 6\nlfemur 1 2\n");
  Result result = RunInspect({"--asf", Data("07.asf"), "--amc", path});
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr(path + ":5: expected 3 values for segment 'lfemur', got 2"));

  result = RunInspect({"--asf", Data("no-such.asf")});
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("NOT_FOUND"));
}

TEST(InspectMainTest, HelpPrintsUsageAndSucceeds) {
  Result result = RunInspect({"--help"});
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("Usage: motionq-inspect"));
}

TEST(InspectMainTest, BadArgumentsPrintUsageAndExitTwo) {
  const std::vector<std::vector<std::string>> cases = {{},
                                                       {"--amc", "x.amc"},
                                                       {"--asf"},
                                                       {"--asf", "a.asf", "--fps", "-3"},
                                                       {"--asf", "a.asf", "--fps", "abc"},
                                                       {"--asf", "a.asf", "--verbose"}};
  for (const std::vector<std::string>& arguments : cases) {
    Result result = RunInspect(arguments);
    EXPECT_EQ(result.exit_code, 2) << ::testing::PrintToString(arguments) << "\n" << result.output;
    EXPECT_THAT(result.output, HasSubstr("Usage: motionq-inspect"))
        << ::testing::PrintToString(arguments);
  }
}

}  // namespace
}  // namespace motionq
