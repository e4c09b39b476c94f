#include "core/bvh_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "tests/core/acclaim_test_util.h"

namespace motionq {
namespace {

using ::motionq::testing::ExpectErrorAt;
using ::motionq::testing::ExpectSameErrorWhenChunked;
using ::motionq::testing::LineOf;
using ::motionq::testing::Mutate;
using ::motionq::testing::ReadFileOrFail;
using ::motionq::testing::ReplaceOnce;
using ::motionq::testing::TestDataPath;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;

constexpr char kSource[] = "tiny.bvh";

// Mixed channel orders and counts (6, 3, 1, 0), two End Sites, three frames of 10 values.
constexpr char kTinyBvh[] = R"(HIERARCHY
ROOT Hips
{
	OFFSET 0 0 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT LeftUpLeg
	{
		OFFSET 1 -1 0
		CHANNELS 3 Yrotation Xrotation Zrotation
		JOINT LeftLeg
		{
			OFFSET 0 -4 0
			CHANNELS 1 Xrotation
			End Site
			{
				OFFSET 0 -4 0.5
			}
		}
	}
	JOINT Chest
	{
		OFFSET 0 2 0
		CHANNELS 0
		End Site
		{
			OFFSET 0 3 0
		}
	}
}
MOTION
Frames: 3
Frame Time: 0.0333333
1 2 3 4 5 6 7 8 9 10
11 12 13 14 15 16 17 18 19 20
21 22 23 24 25 26 27 28 29 30
)";

std::vector<double> TinyValues() {
  std::vector<double> values;
  for (int v = 1; v <= 30; ++v) values.push_back(v);
  return values;
}

BvhReaderOptions Options() {
  BvhReaderOptions options;
  options.source_name = kSource;
  return options;
}

absl::StatusOr<BvhClip> Parse(const std::string& text,
                              const BvhReaderOptions& options = Options()) {
  return ParseBvh(text, options);
}

std::string ToCrlf(std::string_view text) {
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  return crlf;
}

// Whole, byte by byte and in pieces of every size up to 64 give the same result.
void ExpectSameWholeAndChunked(const std::string& text) {
  const absl::StatusOr<BvhClip> whole = Parse(text);
  for (std::size_t piece = 1; piece <= 64; ++piece) {
    BvhReader reader(Options());
    for (std::size_t pos = 0; pos < text.size(); pos += piece) {
      reader.Feed(std::string_view(text).substr(pos, piece)).IgnoreError();
    }
    absl::StatusOr<BvhClip> chunked = reader.Finish();
    ASSERT_EQ(whole.ok(), chunked.ok()) << "piece " << piece << ": " << chunked.status();
    if (!whole.ok()) {
      EXPECT_EQ(whole.status(), chunked.status()) << "piece " << piece;
      continue;
    }
    EXPECT_EQ(whole->motion.values, chunked->motion.values) << "piece " << piece;
    EXPECT_EQ(whole->motion.fps, chunked->motion.fps);
    EXPECT_EQ(whole->skeleton.joints.size(), chunked->skeleton.joints.size());
  }
}

TEST(BvhReaderTest, ReadsTheHierarchy) {
  absl::StatusOr<BvhClip> clip = Parse(kTinyBvh);
  ASSERT_TRUE(clip.ok()) << clip.status();
  const BvhSkeleton& skeleton = clip->skeleton;
  ASSERT_EQ(skeleton.joints.size(), 6u);
  EXPECT_EQ(skeleton.joints[0].name, "Hips");
  EXPECT_EQ(skeleton.joints[0].parent, -1);
  EXPECT_THAT(skeleton.joints[0].children, ElementsAre(1, 4));
  EXPECT_THAT(skeleton.joints[0].channels,
              ElementsAre(BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition,
                          BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation));
  EXPECT_EQ(skeleton.joints[1].name, "LeftUpLeg");
  EXPECT_THAT(skeleton.joints[1].offset, ElementsAre(1, -1, 0));
  EXPECT_THAT(skeleton.joints[1].channels,
              ElementsAre(BvhChannel::kYrotation, BvhChannel::kXrotation, BvhChannel::kZrotation));
  EXPECT_THAT(skeleton.joints[2].channels, ElementsAre(BvhChannel::kXrotation));
  EXPECT_TRUE(skeleton.joints[3].end_site);
  EXPECT_EQ(skeleton.joints[3].name, "LeftLeg End Site");
  EXPECT_EQ(skeleton.joints[3].parent, 2);
  EXPECT_THAT(skeleton.joints[3].offset, ElementsAre(0, -4, 0.5));
  EXPECT_TRUE(skeleton.joints[4].channels.empty());
  EXPECT_TRUE(skeleton.joints[5].end_site);
  EXPECT_THAT(skeleton.channel_offset, ElementsAre(0, 6, 9, 10, 10, 10, 10));
  EXPECT_EQ(skeleton.channel_count(), 10);
  EXPECT_EQ(skeleton.FindJoint("leftleg"), 2);
  EXPECT_EQ(skeleton.FindJoint("LeftLeg End Site"), std::nullopt);
}

TEST(BvhReaderTest, ReadsFramesAndTheFrameRate) {
  absl::StatusOr<BvhClip> clip = Parse(kTinyBvh);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->motion.channel_count, 10);
  EXPECT_EQ(clip->motion.frame_count(), 3);
  EXPECT_EQ(clip->declared_frames, 3);
  EXPECT_EQ(clip->motion.angle_unit, AngleUnit::kDegrees);
  EXPECT_THAT(clip->motion.values, ElementsAreArray(TinyValues()));
  EXPECT_EQ(clip->motion.fps, 30.0);  // 1 / 0.0333333 = 30.00003, a whole rate
}

TEST(BvhReaderTest, FrameRateIsRoundedOnlyNearAWholeNumber) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"0.0083333", 120.0}, {"0.016666666666666666", 60.0},
      {".04", 25.0},        {"0.011", 1 / 0.011},
      {"2", 0.5},           {"1e-2", 100.0}};
  for (const auto& [time, fps] : cases) {
    absl::StatusOr<BvhClip> clip =
        Parse(ReplaceOnce(kTinyBvh, "Frame Time: 0.0333333", "Frame Time: " + time));
    ASSERT_TRUE(clip.ok()) << clip.status();
    EXPECT_DOUBLE_EQ(clip->motion.fps, fps) << time;
  }
}

TEST(BvhReaderTest, AcceptsCrlfTabsSpacesBracesOnTheLineCaseAndBlankLines) {
  std::string text = ReplaceOnce(kTinyBvh, "ROOT Hips\n{", "root Hips {");
  text = ReplaceOnce(text, "\tJOINT Chest\n\t{", "\n\n    joint   Chest\t{   ");
  text = ReplaceOnce(text, "CHANNELS 1 Xrotation", "channels\t1  XROTATION");
  text = ReplaceOnce(text, "MOTION\nFrames: 3\nFrame Time: 0.0333333",
                     "motion\nFRAMES:3\nFrame  time :\t0.0333333\n");
  text = ReplaceOnce(text, "11 12 13", "\t11\t12  13");
  for (const std::string& variant : {text, ToCrlf(text), "\xEF\xBB\xBF" + text}) {
    absl::StatusOr<BvhClip> clip = Parse(variant);
    ASSERT_TRUE(clip.ok()) << clip.status();
    EXPECT_THAT(clip->motion.values, ElementsAreArray(TinyValues()));
    EXPECT_EQ(clip->skeleton.joints[4].name, "Chest");
    EXPECT_EQ(clip->motion.fps, 30.0);
  }
}

TEST(BvhReaderTest, JointNamesMayHoldBlanksAndColons) {
  std::string text = ReplaceOnce(kTinyBvh, "ROOT Hips", "ROOT mixamorig:Hips");
  text = ReplaceOnce(text, "JOINT LeftUpLeg", "JOINT Bip01 L Thigh");
  absl::StatusOr<BvhClip> clip = Parse(text);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->skeleton.joints[0].name, "mixamorig:Hips");
  EXPECT_EQ(clip->skeleton.joints[1].name, "Bip01 L Thigh");
}

TEST(BvhReaderTest, AnyChannelOrderAndPositionsOnJoints) {
  std::string text = ReplaceOnce(kTinyBvh, "CHANNELS 3 Yrotation Xrotation Zrotation",
                                 "CHANNELS 6 Zrotation Xposition Yrotation Yposition Xrotation "
                                 "Zposition");
  text = ReplaceOnce(text, "1 2 3 4 5 6 7 8 9 10", "1 2 3 4 5 6 7 8 9 10 -1 -2 -3");
  text = ReplaceOnce(text, "11 12 13 14 15 16 17 18 19 20", "1 2 3 4 5 6 7 8 9 10 -1 -2 -3");
  text = ReplaceOnce(text, "21 22 23 24 25 26 27 28 29 30", "1 2 3 4 5 6 7 8 9 10 -1 -2 -3");
  absl::StatusOr<BvhClip> clip = Parse(text);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->motion.channel_count, 13);
  EXPECT_THAT(clip->skeleton.joints[1].channels,
              ElementsAre(BvhChannel::kZrotation, BvhChannel::kXposition, BvhChannel::kYrotation,
                          BvhChannel::kYposition, BvhChannel::kXrotation, BvhChannel::kZposition));
}

TEST(BvhReaderTest, JointWithoutChannelsLineHasNone) {
  absl::StatusOr<BvhClip> clip = Parse(ReplaceOnce(kTinyBvh, "\t\tCHANNELS 0\n", ""));
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_TRUE(clip->skeleton.joints[4].channels.empty());
}

TEST(BvhReaderTest, RowCountMayDifferFromFramesByOne) {
  for (const std::string frames : {"Frames: 2", "Frames: 4"}) {
    absl::StatusOr<BvhClip> clip = Parse(ReplaceOnce(kTinyBvh, "Frames: 3", frames));
    ASSERT_TRUE(clip.ok()) << frames << ": " << clip.status();
    EXPECT_EQ(clip->motion.frame_count(), 3);
    EXPECT_EQ(clip->declared_frames, frames == "Frames: 2" ? 2 : 4);
  }
}

TEST(BvhReaderTest, LastLineWithoutLineEnd) {
  std::string text = kTinyBvh;
  text.pop_back();
  absl::StatusOr<BvhClip> clip = Parse(text);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_THAT(clip->motion.values, ElementsAreArray(TinyValues()));
}

TEST(BvhReaderTest, ChunkedEqualsWhole) {
  ExpectSameWholeAndChunked(kTinyBvh);
  ExpectSameWholeAndChunked(ToCrlf(kTinyBvh));
  ExpectSameWholeAndChunked(ReplaceOnce(kTinyBvh, "16 17", "16 1x"));  // and errors alike
}

TEST(BvhReaderTest, SkeletonIsAvailableOnceTheRootCloses) {
  BvhReader reader(Options());
  const std::string_view text = kTinyBvh;
  const std::size_t motion = text.find("MOTION");
  ASSERT_TRUE(reader.Feed(text.substr(0, motion - 2)).ok());
  EXPECT_EQ(reader.skeleton(), nullptr);
  ASSERT_TRUE(reader.Feed(text.substr(motion - 2, 2)).ok());
  ASSERT_NE(reader.skeleton(), nullptr);
  EXPECT_EQ(reader.skeleton()->channel_count(), 10);
  ASSERT_TRUE(reader.Feed(text.substr(motion, text.find("11 12") - motion)).ok());
  EXPECT_EQ(reader.frames_read(), 1);
}

TEST(BvhReaderTest, HierarchyAlone) {
  const std::string text(kTinyBvh, std::string_view(kTinyBvh).find("MOTION"));
  absl::StatusOr<BvhSkeleton> skeleton = ParseBvhHierarchy(text, Options());
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  EXPECT_EQ(skeleton->joints.size(), 6u);
  EXPECT_EQ(skeleton->channel_count(), 10);

  ExpectErrorAt(ParseBvhHierarchy(kTinyBvh, Options()).status(), absl::StatusCode::kInvalidArgument,
                kSource, LineOf(kTinyBvh, "21 22"), "expected the HIERARCHY section alone");
  ExpectErrorAt(ParseBvhHierarchy(text.substr(0, text.size() - 3), Options()).status(),
                absl::StatusCode::kInvalidArgument, kSource, LineOf(kTinyBvh, "MOTION") - 2,
                "the hierarchy is incomplete");
}

// One test per rejection rule: the status names the line and what was expected, whole and
// chunked alike, and no clip comes back.
struct Rejection {
  std::string name;
  std::string from;     // replaced in kTinyBvh ...
  std::string to;       // ... by this
  std::string line_of;  // the error is on the line where this text starts (after replacing) ...
  std::string fragment;
  int below = 0;  // ... or this many lines below it
};

class BvhRejectionTest : public ::testing::TestWithParam<Rejection> {};

TEST_P(BvhRejectionTest, NamesTheLineWholeAndChunked) {
  const Rejection& rejection = GetParam();
  const std::string text = ReplaceOnce(kTinyBvh, rejection.from, rejection.to);
  const int line = LineOf(text, rejection.line_of) + rejection.below;
  ASSERT_GT(line, rejection.below) << rejection.line_of;
  absl::StatusOr<BvhClip> clip = Parse(text);
  ASSERT_FALSE(clip.ok());
  ExpectErrorAt(clip.status(), absl::StatusCode::kInvalidArgument, kSource, line,
                rejection.fragment);

  // Fed in 5-byte pieces: the same error, and it sticks.
  ExpectSameErrorWhenChunked(BvhReader(Options()), text, 5, clip.status());
}

INSTANTIATE_TEST_SUITE_P(
    Rules, BvhRejectionTest,
    ::testing::Values(
        // The hierarchy's structure.
        Rejection{"NoHierarchyKeyword", "HIERARCHY\n", "HIERARCHY x\n", "HIERARCHY x",
                  "expected HIERARCHY, got 'HIERARCHY x'"},
        Rejection{"NoRoot", "ROOT Hips", "JOINT Hips", "JOINT Hips",
                  "expected 'ROOT name', got 'JOINT Hips'"},
        Rejection{"RootWithoutName", "ROOT Hips", "ROOT", "ROOT",
                  "expected a joint name after ROOT"},
        Rejection{"JointWithoutName", "JOINT Chest", "JOINT {", "JOINT {",
                  "expected a joint name after JOINT"},
        Rejection{"NoOpeningBrace", "ROOT Hips\n{", "ROOT Hips\nOFFSET 0 0 0",
                  "OFFSET 0 0 0\n\tOFF",
                  "expected '{' to open the block of joint 'Hips', got 'OFFSET 0 0 0'"},
        Rejection{"EndWithoutSite", "\t\t\tEnd Site\n", "\t\t\tEnd Sight\n", "End Sight",
                  "expected 'End Site', got 'End Sight'"},
        Rejection{"UnknownKeyword", "CHANNELS 0", "MUSCLES 0", "MUSCLES",
                  "expected OFFSET, CHANNELS, JOINT, End Site or '}' in the block of joint "
                  "'Chest', got 'MUSCLES 0'"},
        Rejection{"StrayBrace", "CHANNELS 0", "{", "{\n\t\tEnd",
                  "in the block of joint 'Chest', got '{'"},
        Rejection{"DuplicateJoint", "JOINT Chest", "JOINT LEFTLEG", "JOINT LEFTLEG",
                  "duplicate joint name 'LEFTLEG' (names are matched ignoring case)"},
        Rejection{"SecondRootInside", "JOINT Chest", "ROOT Chest", "ROOT Chest",
                  "ROOT inside the block of joint 'Hips'"},
        Rejection{"SecondRootAfter", "MOTION\n", "ROOT Other\n{\n}\nMOTION\n", "ROOT Other",
                  "a second ROOT: expected MOTION"},
        Rejection{"NoMotionKeyword", "MOTION\n", "MOTIONS\n", "MOTIONS",
                  "expected MOTION after the hierarchy, got 'MOTIONS'"},
        Rejection{"ChildOfEndSite", "\t\t\t\tOFFSET 0 -4 0.5\n",
                  "\t\t\t\tOFFSET 0 -4 0.5\n\t\t\t\tJOINT Toe\n", "JOINT Toe",
                  "an End Site has no children"},
        Rejection{"ChildBeforeOffset", "\t\tOFFSET 0 2 0\n\t\tCHANNELS 0\n", "\t\tCHANNELS 0\n",
                  "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 3",
                  "joint 'Chest' needs its OFFSET before its first child"},
        Rejection{"BlockWithoutOffset", "\t\t\t\tOFFSET 0 -4 0.5\n", "", "\t\t\t}\n\t\t}\n\t}",
                  "the block of the End Site of joint 'LeftLeg' closes without an OFFSET"},
        // OFFSET.
        Rejection{"OffsetTooShort", "OFFSET 1 -1 0", "OFFSET 1 -1", "OFFSET 1 -1",
                  "expected OFFSET x y z (3 numbers) for joint 'LeftUpLeg', got 2"},
        Rejection{"OffsetTooLong", "OFFSET 1 -1 0", "OFFSET 1 -1 0 0", "OFFSET 1 -1 0 0",
                  "expected OFFSET x y z (3 numbers) for joint 'LeftUpLeg', got 4"},
        Rejection{"OffsetNotANumber", "OFFSET 1 -1 0", "OFFSET 1 -1 zero", "OFFSET 1 -1 zero",
                  "OFFSET value 3 of joint 'LeftUpLeg': expected a number, got 'zero'"},
        Rejection{"OffsetNotFinite", "OFFSET 1 -1 0", "OFFSET 1 nan 0", "OFFSET 1 nan",
                  "expected a finite number, got 'nan'"},
        Rejection{"SecondOffset", "CHANNELS 0", "OFFSET 0 2 0", "OFFSET 0 2 0\n\t\tEnd",
                  "second OFFSET for joint 'Chest'"},
        // CHANNELS.
        Rejection{"ChannelCountTooLarge", "CHANNELS 0", "CHANNELS 7", "CHANNELS 7",
                  "expected a channel count from 0 to 6 after CHANNELS, got '7'"},
        Rejection{"ChannelCountNegative", "CHANNELS 0", "CHANNELS -1", "CHANNELS -1",
                  "expected a channel count from 0 to 6 after CHANNELS, got '-1'"},
        Rejection{"ChannelCountMissing", "CHANNELS 0", "CHANNELS", "CHANNELS\n",
                  "after CHANNELS, got end of line"},
        Rejection{"ChannelCountMismatch", "CHANNELS 1 Xrotation", "CHANNELS 2 Xrotation",
                  "CHANNELS 2", "CHANNELS 2 for joint 'LeftLeg' names 1 channel"},
        Rejection{"ChannelCountShort", "CHANNELS 1 Xrotation", "CHANNELS 1 Xrotation Yrotation",
                  "CHANNELS 1", "CHANNELS 1 for joint 'LeftLeg' names 2 channels"},
        Rejection{"UnknownChannel", "CHANNELS 1 Xrotation", "CHANNELS 1 Xrot", "CHANNELS 1",
                  "expected a channel name (Xposition, Yposition, Zposition, Xrotation, "
                  "Yrotation or Zrotation), got 'Xrot'"},
        Rejection{"RepeatedChannel", "CHANNELS 3 Yrotation Xrotation Zrotation",
                  "CHANNELS 3 Yrotation Xrotation yrotation", "CHANNELS 3",
                  "channel Yrotation listed twice for joint 'LeftUpLeg'"},
        Rejection{"SecondChannels", "CHANNELS 1 Xrotation", "CHANNELS 1 Xrotation\nCHANNELS 0",
                  "CHANNELS 0\n\t\t\tEnd", "second CHANNELS for joint 'LeftLeg'"},
        Rejection{"ChannelsAfterChild",
                  "\t\tCHANNELS 0\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 3 0\n\t\t}\n",
                  "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 3 0\n\t\t}\n\t\tCHANNELS 0\n",
                  "\t\tCHANNELS 0", "CHANNELS of joint 'Chest' after its first child"},
        Rejection{"ChannelsInEndSite", "OFFSET 0 3 0", "OFFSET 0 3 0\nCHANNELS 0",
                  "CHANNELS 0\n\t\t}", "an End Site has no CHANNELS"},
        // The MOTION header.
        Rejection{"FramesMissing", "Frames: 3", "Frame: 3", "Frame: 3",
                  "expected 'Frames: N' (a count of at least 0), got 'Frame: 3'"},
        Rejection{"FramesNotANumber", "Frames: 3", "Frames: three", "Frames: three",
                  "expected 'Frames: N'"},
        Rejection{"FramesNegative", "Frames: 3", "Frames: -3", "Frames: -3",
                  "expected 'Frames: N' (a count of at least 0), got 'Frames: -3'"},
        Rejection{"FramesWithJunk", "Frames: 3", "Frames: 3 frames", "Frames: 3",
                  "expected 'Frames: N'"},
        Rejection{"FrameTimeMissing", "Frame Time: 0.0333333", "Frame Rate: 30", "Frame Rate",
                  "expected 'Frame Time: T' (seconds per frame, a positive number), got "
                  "'Frame Rate: 30'"},
        Rejection{"FrameTimeZero", "Frame Time: 0.0333333", "Frame Time: 0", "Frame Time",
                  "expected 'Frame Time: T' (seconds per frame, a positive number)"},
        Rejection{"FrameTimeNegative", "Frame Time: 0.0333333", "Frame Time: -0.03", "Frame Time",
                  "expected 'Frame Time: T'"},
        Rejection{"FrameTimeNaN", "Frame Time: 0.0333333", "Frame Time: nan", "Frame Time",
                  "expected 'Frame Time: T'"},
        Rejection{"FrameTimeTiny", "Frame Time: 0.0333333", "Frame Time: 1e-320", "Frame Time",
                  "Frame Time '1e-320' is too small to give a frame rate"},
        // Frames.
        Rejection{"TooFewValues", "11 12 13 14 15 16 17 18 19 20", "11 12 13 14 15 16 17 18 19",
                  "11 12", "frame 2: expected 10 values (one per channel), got 9"},
        Rejection{"TooManyValues", "11 12 13 14 15 16 17 18 19 20",
                  "11 12 13 14 15 16 17 18 19 20 21", "11 12",
                  "frame 2: expected 10 values (one per channel), got 11"},
        Rejection{"ValueNotANumber", "17 18 19", "17 x18 19", "11 12",
                  "frame 2, value 8 (LeftUpLeg Xrotation): expected a number, got 'x18'"},
        Rejection{"ValueNotFinite", "29 30", "29 1e999", "21 22",
                  "frame 3, value 10 (LeftLeg Xrotation): expected a finite number, got '1e999'"},
        Rejection{"ValueInfinite", "11 12", "-inf 12", "-inf 12",
                  "frame 2, value 1 (Hips Xposition): expected a finite number, got '-inf'"},
        Rejection{"CommentInFrames", "11 12 13 14 15 16 17 18 19 20", "# eleven", "# eleven",
                  "expected a frame of 10 values, got '# eleven'"},
        Rejection{"TooManyRows", "Frames: 3", "Frames: 1", "21 22",
                  "frame 3 is beyond the 1 frames declared by 'Frames:' at line 31"},
        Rejection{"TooFewRows", "Frames: 3", "Frames: 5", "Frames: 5",
                  "'Frames: 5' but the file ends after 3 frame lines (truncated?"},
        Rejection{"NoFrames",
                  "1 2 3 4 5 6 7 8 9 10\n11 12 13 14 15 16 17 18 19 20\n21 22 23 24 25 26 27 28 "
                  "29 30\n",
                  "\n", "Frame Time", "no frames: expected a line of values after 'Frame Time:'",
                  1},
        Rejection{"TruncatedInHierarchy",
                  "\t}\n}\nMOTION\nFrames: 3\nFrame Time: 0.0333333\n1 2 3 4 5 6 7 8 9 10\n11 12 "
                  "13 14 15 16 17 18 19 20\n21 22 23 24 25 26 27 28 29 30\n",
                  "", "\t\t\tOFFSET 0 3 0", "inside the hierarchy (2 blocks not closed by '}')", 1},
        Rejection{"TruncatedBeforeMotion",
                  "MOTION\nFrames: 3\nFrame Time: 0.0333333\n1 2 3 4 5 6 7 8 9 10\n11 12 13 14 15 "
                  "16 17 18 19 20\n21 22 23 24 25 26 27 28 29 30\n",
                  "", "\t}\n}", "unexpected end of input: expected MOTION after the hierarchy", 1},
        Rejection{"TruncatedBeforeFrameTime",
                  "Frame Time: 0.0333333\n1 2 3 4 5 6 7 8 9 10\n11 12 13 14 15 16 17 18 19 20\n21 "
                  "22 23 24 25 26 27 28 29 30\n",
                  "", "Frames: 3", "expected 'Frame Time: T' after 'Frames:'"},
        // Bytes.
        Rejection{"NulByteInHierarchy", "JOINT Chest", std::string("JOINT Ch\0est", 12), "JOINT Ch",
                  "binary data (byte '\\x00') in a text file"},
        Rejection{"ControlByteInFrames", "11 12", "11 \x1b 12", "11 \x1b",
                  "binary data (byte '\\x1b') in a text file"},
        Rejection{"NonTextBytes", "11 12", "\xff\xfe 12", "\xff\xfe",
                  "frame 2, value 1 (Hips Xposition): expected a number, got '\\xff\\xfe'"}),
    [](const ::testing::TestParamInfo<Rejection>& info) { return info.param.name; });

TEST(BvhReaderTest, RejectsASkeletonWithoutChannels) {
  ExpectErrorAt(Parse("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\nJOINT b\n{\nOFFSET 0 1 "
                      "0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n\n")
                    .status(),
                absl::StatusCode::kInvalidArgument, kSource, 10,
                "the skeleton has no channels, so frames could hold no values");
}

TEST(BvhReaderTest, RejectsAnEmptyInput) {
  for (const std::string text : {"", "\n\n", "\r\n"}) {
    absl::StatusOr<BvhClip> clip = Parse(text);
    EXPECT_EQ(clip.status().code(), absl::StatusCode::kInvalidArgument) << clip.status();
    EXPECT_NE(clip.status().message().find("empty input: expected HIERARCHY"), std::string::npos)
        << clip.status();
  }
}

TEST(BvhReaderTest, RejectsRandomBinary) {
  std::mt19937 random(11);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(random());
  ExpectErrorAt(Parse(garbage).status(), absl::StatusCode::kInvalidArgument, kSource, 1,
                "binary data");
}

TEST(BvhReaderTest, RandomEditsGiveAClipOrALineNumberedError) {
  std::mt19937 random(1805);
  for (int round = 0; round < 3000; ++round) {
    const std::string text = Mutate(kTinyBvh, random, 1 + round % 4);
    absl::StatusOr<BvhClip> clip = Parse(text);
    if (clip.ok()) {
      EXPECT_GT(clip->motion.frame_count(), 0);
      EXPECT_EQ(clip->motion.channel_count, clip->skeleton.channel_count());
      EXPECT_EQ(clip->motion.values.size(),
                static_cast<std::size_t>(clip->motion.frame_count()) * clip->motion.channel_count);
      continue;
    }
    EXPECT_EQ(clip.status().code(), absl::StatusCode::kInvalidArgument) << clip.status();
    EXPECT_EQ(std::string(clip.status().message()).rfind(std::string(kSource) + ":", 0), 0u)
        << clip.status();
  }
}

TEST(BvhReaderTest, FrameCapIsResourceExhausted) {
  BvhReaderOptions options = Options();
  options.max_frames = 2;
  ExpectErrorAt(Parse(kTinyBvh, options).status(), absl::StatusCode::kResourceExhausted, kSource,
                LineOf(kTinyBvh, "Frames: 3"), "'Frames: 3' is more than the limit of 2 frames");
  ExpectErrorAt(Parse(ReplaceOnce(kTinyBvh, "Frames: 3", "Frames: 2"), options).status(),
                absl::StatusCode::kResourceExhausted, kSource, LineOf(kTinyBvh, "21 22"),
                "more than the limit of 2 frames");
}

TEST(BvhReaderTest, JointAndChannelCapsAreResourceExhausted) {
  BvhReaderOptions options = Options();
  options.max_joints = 5;
  ExpectErrorAt(Parse(kTinyBvh, options).status(), absl::StatusCode::kResourceExhausted, kSource,
                LineOf(kTinyBvh, "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 3 0"),
                "more than the limit of 5 joints (End Sites included)");
  options = Options();
  options.max_channels = 9;
  ExpectErrorAt(Parse(kTinyBvh, options).status(), absl::StatusCode::kResourceExhausted, kSource,
                LineOf(kTinyBvh, "CHANNELS 1 Xrotation"), "more than the limit of 9 channels");
}

// Chunked input against the caps is core/internal/line_splitter's, tested there.
TEST(BvhReaderTest, LineCapIsResourceExhausted) {
  BvhReaderOptions options = Options();
  options.max_line_length = 24;
  ExpectErrorAt(Parse(kTinyBvh, options).status(), absl::StatusCode::kResourceExhausted, kSource,
                LineOf(kTinyBvh, "\tCHANNELS 6"), "line longer than the limit of 24 bytes");
}

TEST(BvhReaderTest, ByteCapIsResourceExhausted) {
  BvhReaderOptions options = Options();
  options.max_bytes = 100;
  absl::Status status = Parse(kTinyBvh, options).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted) << status;
  EXPECT_NE(status.message().find("exceeds the limit of 100 bytes"), std::string::npos) << status;
}

TEST(BvhReaderTest, FeedAfterFinishFails) {
  BvhReader reader(Options());
  ASSERT_TRUE(reader.Feed(kTinyBvh).ok());
  ASSERT_TRUE(reader.Finish().ok());
  EXPECT_EQ(reader.Feed("1\n").code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(reader.Finish().status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(BvhReaderTest, MissingFileIsNotFound) {
  EXPECT_EQ(ReadBvhFile(TestDataPath("no-such-file.bvh")).status().code(),
            absl::StatusCode::kNotFound);
}

TEST(BvhReaderTest, FileErrorsNameThePath) {
  const std::string path = ::testing::TempDir() + "/bvh_reader_test_bad.bvh";
  {
    std::ofstream out(path, std::ios::binary);
    out << ReplaceOnce(kTinyBvh, "17 18 19", "17 18");
  }
  ExpectErrorAt(ReadBvhFile(path).status(), absl::StatusCode::kInvalidArgument, path,
                LineOf(kTinyBvh, "11 12"), "frame 2: expected 10 values");
  std::remove(path.c_str());
}

// The shipped excerpt of cgspeed's CMU conversion and fairmotion's synthetic chain.
TEST(BvhReaderTest, ReadsShippedFiles) {
  absl::StatusOr<BvhClip> cmu = ReadBvhFile(TestDataPath("bvh/01_01.bvh"));
  ASSERT_TRUE(cmu.ok()) << cmu.status();
  EXPECT_EQ(cmu->skeleton.joints.size(), 38u);  // 31 joints and 7 End Sites
  EXPECT_EQ(cmu->skeleton.channel_count(), 96);
  EXPECT_EQ(cmu->motion.fps, 120.0);
  EXPECT_EQ(cmu->motion.frame_count(), cmu->declared_frames);
  EXPECT_EQ(cmu->skeleton.joints[0].name, "Hips");
  EXPECT_THAT(cmu->skeleton.joints[1].channels,
              ElementsAre(BvhChannel::kZrotation, BvhChannel::kYrotation, BvhChannel::kXrotation));

  absl::StatusOr<BvhClip> chain = ReadBvhFile(TestDataPath("bvh/sinusoidal.bvh"));
  ASSERT_TRUE(chain.ok()) << chain.status();
  EXPECT_EQ(chain->motion.frame_count(), 120);
  EXPECT_EQ(chain->motion.fps, 60.0);
  EXPECT_EQ(chain->skeleton.channel_count(), 15);
  EXPECT_EQ(chain->motion.frames()(1, 9), -89.0);
}

TEST(BvhReaderTest, ReadsTheWholeCgspeedClipWhenPresent) {
  const std::filesystem::path path =
      std::filesystem::path(MOTIONQ_SHARED_DATA_DIR) / "bvh" / "01_01.bvh";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
  const std::string text = ReadFileOrFail(path.string());
  absl::StatusOr<BvhClip> whole = ParseBvh(text);
  ASSERT_TRUE(whole.ok()) << whole.status();
  EXPECT_EQ(whole->motion.frame_count(), 2752);
  std::mt19937 random(3);
  BvhReader reader;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t piece = std::uniform_int_distribution<std::size_t>(1, 9000)(random);
    ASSERT_TRUE(reader.Feed(std::string_view(text).substr(pos, piece)).ok());
    pos += piece;
  }
  absl::StatusOr<BvhClip> chunked = reader.Finish();
  ASSERT_TRUE(chunked.ok()) << chunked.status();
  EXPECT_EQ(whole->motion.values, chunked->motion.values);
}

}  // namespace
}  // namespace motionq
