// Runs the built motionq-inspect binary and checks its output and exit status.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

namespace motionq {
namespace {

using ::testing::HasSubstr;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

Result RunInspect(const std::string& arguments) {
  const std::string command =
      std::string("'") + MOTIONQ_BIN_DIR + "/motionq-inspect' " + arguments + " 2>&1";
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  for (std::size_t got; (got = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) {
    result.output.append(buffer.data(), got);
  }
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string Data(const std::string& name) {
  return std::string("'") + MOTIONQ_TEST_DATA_DIR + "/" + name + "'";
}

TEST(InspectMainTest, PrintsSkeletonChannelsFramesAndDuration) {
  Result result = RunInspect("--asf " + Data("07.asf") + " --amc " + Data("07_01.amc"));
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
      RunInspect("--asf=" + Data("09.asf") + " --amc=" + Data("09_01.amc") + " --fps 60");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("frames: 148\nfps: 60\nduration: 2.467 s\n"));
}

TEST(InspectMainTest, SkeletonOnly) {
  Result result = RunInspect("--asf " + Data("16.asf"));
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("channels: 62"));
  EXPECT_THAT(result.output, ::testing::Not(HasSubstr("frames:")));
}

TEST(InspectMainTest, BadInputExitsOneWithTheReadersMessage) {
  const std::string path = ::testing::TempDir() + "/inspect_main_test_bad.amc";
  {
    std::ofstream out(path);
    out << ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 1 2 3 4 5 6\nlfemur 1 2\n";
  }
  Result result = RunInspect("--asf " + Data("07.asf") + " --amc '" + path + "'");
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr(path + ":5: expected 3 values for segment 'lfemur', got 2"));
  std::remove(path.c_str());

  result = RunInspect("--asf " + Data("no-such.asf"));
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("NOT_FOUND"));
}

TEST(InspectMainTest, HelpPrintsUsageAndSucceeds) {
  Result result = RunInspect("--help");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("Usage: motionq-inspect"));
}

TEST(InspectMainTest, BadArgumentsPrintUsageAndExitTwo) {
  for (const std::string& arguments :
       {std::string(""), std::string("--amc x.amc"), std::string("--asf"),
        std::string("--asf a.asf --fps -3"), std::string("--asf a.asf --fps abc"),
        std::string("--asf a.asf --verbose")}) {
    Result result = RunInspect(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments << "\n" << result.output;
    EXPECT_THAT(result.output, HasSubstr("Usage: motionq-inspect")) << arguments;
  }
}

}  // namespace
}  // namespace motionq
