#include "core/amc_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/asf_reader.h"
#include "tests/core/acclaim_test_util.h"

namespace motionq {
namespace {

using ::motionq::testing::CountBareIntegerLines;
using ::motionq::testing::ExpectErrorAt;
using ::motionq::testing::ExpectSameErrorWhenChunked;
using ::motionq::testing::kTinyAsf;
using ::motionq::testing::LineOf;
using ::motionq::testing::Mutate;
using ::motionq::testing::ReadFileOrFail;
using ::motionq::testing::ReplaceOnce;
using ::motionq::testing::ShippedClip;
using ::motionq::testing::ShippedClips;
using ::motionq::testing::TestDataPath;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;

constexpr char kSource[] = "tiny.amc";

// Three frames for kTinyAsf; frame 2 lists its segments in another order.
constexpr char kTinyAmc[] = R"(#!OML:ASF tiny.asf
:FULLY-SPECIFIED
:DEGREES
1
root 1 2 3 4 5 6
lfemur 7 8 9
ltibia 10
2
root 11 12 13 14 15 16
ltibia 20
lfemur 17 18 19
3
root 21 22 23 24 25 26
lfemur 27 28 29
ltibia 30
)";

std::vector<double> TinyValues() {
  std::vector<double> values;
  for (int v = 1; v <= 30; ++v) values.push_back(v);
  return values;
}

const Skeleton& TinySkeleton() {
  static const Skeleton* skeleton = [] {
    absl::StatusOr<Skeleton> parsed = ParseAsf(kTinyAsf);
    EXPECT_TRUE(parsed.ok()) << parsed.status();
    return new Skeleton(parsed.ok() ? *std::move(parsed) : Skeleton());
  }();
  return *skeleton;
}

AmcReaderOptions Options() {
  AmcReaderOptions options;
  options.source_name = kSource;
  return options;
}

absl::StatusOr<Motion> Parse(const std::string& text, const AmcReaderOptions& options = Options()) {
  return ParseAmc(text, TinySkeleton(), options);
}

std::string ToCrlf(std::string_view text) {
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  return crlf;
}

TEST(AmcReaderTest, ReadsFramesIntoSkeletonColumns) {
  absl::StatusOr<Motion> motion = Parse(kTinyAmc);
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_EQ(motion->channel_count, 10);
  EXPECT_EQ(motion->frame_count(), 3);
  EXPECT_EQ(motion->fps, kDefaultFps);
  EXPECT_EQ(motion->angle_unit, AngleUnit::kDegrees);
  EXPECT_THAT(motion->values, ElementsAreArray(TinyValues()));
  EXPECT_EQ(motion->frames()(1, 9), 20.0);
}

TEST(AmcReaderTest, FrameRateIsAnOption) {
  AmcReaderOptions options = Options();
  options.fps = 60;
  absl::StatusOr<Motion> motion = Parse(kTinyAmc, options);
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_EQ(motion->fps, 60.0);
  EXPECT_DOUBLE_EQ(motion->duration_seconds(), 3 / 60.0);
}

TEST(AmcReaderTest, RejectsANonPositiveFrameRate) {
  for (double fps : {0.0, -1.0, std::nan("")}) {
    AmcReaderOptions options = Options();
    options.fps = fps;
    EXPECT_EQ(Parse(kTinyAmc, options).status().code(), absl::StatusCode::kInvalidArgument);
  }
}

TEST(AmcReaderTest, RejectsASkeletonWithoutChannelLayout) {
  Skeleton empty;
  absl::StatusOr<Motion> motion = ParseAmc(kTinyAmc, empty);
  EXPECT_EQ(motion.status().code(), absl::StatusCode::kInvalidArgument) << motion.status();
}

TEST(AmcReaderTest, RadiansAreRecorded) {
  absl::StatusOr<Motion> motion = Parse(ReplaceOnce(kTinyAmc, ":DEGREES", ":RADIANS"));
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_EQ(motion->angle_unit, AngleUnit::kRadians);
}

TEST(AmcReaderTest, WithoutAnAngleKeywordTheSkeletonsUnitApplies) {
  absl::StatusOr<Skeleton> radians = ParseAsf(ReplaceOnce(kTinyAsf, "angle deg", "angle rad"));
  ASSERT_TRUE(radians.ok()) << radians.status();
  absl::StatusOr<Motion> motion = ParseAmc(ReplaceOnce(kTinyAmc, ":DEGREES\n", ""), *radians);
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_EQ(motion->angle_unit, AngleUnit::kRadians);
}

TEST(AmcReaderTest, AcceptsCrlfCaseCommasCommentsAndZeroDofSegments) {
  std::string text = ReplaceOnce(kTinyAmc, "lfemur 7 8 9", "LFemur (7, 8, 9)  # hip");
  text = ReplaceOnce(text, "ltibia 10\n", "ltibia 10\nlhipjoint\n\n# between frames\n");
  text = ReplaceOnce(text, ":FULLY-SPECIFIED", ":fully-specified");
  absl::StatusOr<Motion> motion = Parse(ToCrlf(text));
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_THAT(motion->values, ElementsAreArray(TinyValues()));
}

TEST(AmcReaderTest, PartiallySpecifiedFramesKeepPreviousValues) {
  std::string text = ReplaceOnce(kTinyAmc, ":FULLY-SPECIFIED\n", "");
  text = ReplaceOnce(text, "ltibia 20\n", "");
  absl::StatusOr<Motion> motion = Parse(text);
  ASSERT_TRUE(motion.ok()) << motion.status();
  std::vector<double> expected = TinyValues();
  expected[19] = 10;  // frame 2's ltibia column repeats frame 1
  EXPECT_THAT(motion->values, ElementsAreArray(expected));
}

TEST(AmcReaderTest, ByteByByteEqualsWhole) {
  for (const std::string& text : {std::string(kTinyAmc), ToCrlf(kTinyAmc)}) {
    AmcReader reader(TinySkeleton(), Options());
    for (char c : text) ASSERT_TRUE(reader.Feed(std::string_view(&c, 1)).ok());
    absl::StatusOr<Motion> motion = reader.Finish();
    ASSERT_TRUE(motion.ok()) << motion.status();
    EXPECT_THAT(motion->values, ElementsAreArray(TinyValues()));
  }
}

TEST(AmcReaderTest, CrlfSplitBetweenChunks) {
  const std::string text = ToCrlf(kTinyAmc);
  const std::size_t cr = text.find("\r\n", text.find("ltibia 20"));
  AmcReader reader(TinySkeleton(), Options());
  ASSERT_TRUE(reader.Feed(std::string_view(text).substr(0, cr + 1)).ok());
  ASSERT_TRUE(reader.Feed(std::string_view(text).substr(cr + 1)).ok());
  absl::StatusOr<Motion> motion = reader.Finish();
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_THAT(motion->values, ElementsAreArray(TinyValues()));
}

TEST(AmcReaderTest, LastLineWithoutLineEnd) {
  std::string text = kTinyAmc;
  text.pop_back();
  absl::StatusOr<Motion> motion = Parse(text);
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_THAT(motion->values, ElementsAreArray(TinyValues()));
}

TEST(AmcReaderTest, CountsFramesAsItReads) {
  AmcReader reader(TinySkeleton(), Options());
  const std::string_view text = kTinyAmc;
  ASSERT_TRUE(reader.Feed(text.substr(0, text.find("root 11"))).ok());
  EXPECT_EQ(reader.frames_read(), 2);
  ASSERT_TRUE(reader.Feed(text.substr(text.find("root 11"))).ok());
  EXPECT_EQ(reader.frames_read(), 3);
}

// One test per rejection rule: the status names the line, and no motion comes back.
struct Rejection {
  std::string name;
  std::string from;     // replaced in kTinyAmc ...
  std::string to;       // ... by this
  std::string line_of;  // the error is on the line where this text starts (after replacing)
  std::string fragment;
};

class AmcRejectionTest : public ::testing::TestWithParam<Rejection> {};

TEST_P(AmcRejectionTest, NamesTheLineWholeAndChunked) {
  const Rejection& rejection = GetParam();
  const std::string text = ReplaceOnce(kTinyAmc, rejection.from, rejection.to);
  const int line = LineOf(text, rejection.line_of);
  ASSERT_GT(line, 0) << rejection.line_of;
  absl::StatusOr<Motion> motion = Parse(text);
  ASSERT_FALSE(motion.ok());
  ExpectErrorAt(motion.status(), absl::StatusCode::kInvalidArgument, kSource, line,
                rejection.fragment);

  // Fed in 7-byte pieces: the same error, and it sticks.
  ExpectSameErrorWhenChunked(AmcReader(TinySkeleton(), Options()), text, 7, motion.status());
}

INSTANTIATE_TEST_SUITE_P(
    Rules, AmcRejectionTest,
    ::testing::Values(
        Rejection{"UnparsableNumber", "lfemur 17 18 19", "lfemur 17 1x8 19", "lfemur 17 1x8",
                  "segment 'lfemur' value 2: expected a number, got '1x8'"},
        Rejection{"NaN", "ltibia 20", "ltibia nan", "ltibia nan",
                  "expected a finite number, got 'nan'"},
        Rejection{"Infinity", "ltibia 20", "ltibia -inf", "ltibia -inf",
                  "expected a finite number, got '-inf'"},
        Rejection{"OutOfRange", "ltibia 20", "ltibia 1e999", "ltibia 1e999",
                  "expected a finite number, got '1e999'"},
        Rejection{"TooFewValues", "lfemur 17 18 19", "lfemur 17 18", "lfemur 17 18",
                  "expected 3 values for segment 'lfemur', got 2"},
        Rejection{"TooManyValues", "lfemur 17 18 19", "lfemur 17 18 19 20", "lfemur 17 18 19 20",
                  "expected 3 values for segment 'lfemur', got 4"},
        Rejection{"UnknownSegment", "ltibia 20", "lknee 20", "lknee 20",
                  "segment 'lknee' is not in the skeleton"},
        Rejection{"RepeatedSegment", "ltibia 20\n", "ltibia 20\nLTIBIA 21\n", "LTIBIA 21",
                  "segment 'LTIBIA' appears twice in frame 2"},
        Rejection{"RepeatedZeroDofSegment", "ltibia 20\n", "lhipjoint\nltibia 20\nlhipjoint\n",
                  "lhipjoint\nlfemur", "segment 'lhipjoint' appears twice in frame 2"},
        Rejection{"MissingSegment", "ltibia 20\n", "", "2\nroot 11",
                  "frame 2 has no line for segment 'ltibia'"},
        Rejection{"MissingSegments", "ltibia 20\nlfemur 17 18 19\n", "", "2\nroot 11",
                  "frame 2 has no line for segment 'lfemur' and 1 more"},
        Rejection{"FrameGap", "3\nroot 21", "4\nroot 21", "4\nroot 21",
                  "expected frame number 3, got 4"},
        Rejection{"FrameDisorder", "3\nroot 21", "2\nroot 21", "2\nroot 21",
                  "expected frame number 3, got 2"},
        Rejection{"FirstFrameNotOne", "1\nroot 1 ", "0\nroot 1 ", "0\nroot 1",
                  "expected frame number 1, got 0 (frames are numbered from 1)"},
        Rejection{"NegativeFrame", "3\nroot 21", "-3\nroot 21", "-3\nroot 21",
                  "expected frame number 3, got -3"},
        Rejection{"FrameNumberWithJunk", "2\nroot 11", "2 x\nroot 11", "2 x",
                  "expected frame number 2 alone on its line, got '2 x'"},
        Rejection{"TruncatedLastFrame", "ltibia 30\n", "", "3\nroot 21",
                  "truncated last frame 3 has no line for segment 'ltibia'"},
        Rejection{"TruncatedLastLine", "lfemur 27 28 29\nltibia 30\n", "lfemur 27 2", "lfemur 27 2",
                  "expected 3 values for segment 'lfemur', got 2"},
        Rejection{"DataBeforeFirstFrame", ":DEGREES\n", ":DEGREES\nroot 0 0 0 0 0 0\n",
                  "root 0 0 0", "expected frame number 1 before segment data"},
        Rejection{"KeywordAfterData", "3\nroot 21", ":DEGREES\n3\nroot 21", ":DEGREES\n3",
                  "header keyword ':DEGREES' after frame data"},
        Rejection{"UnknownKeyword", ":DEGREES", ":GRADIANS", ":GRADIANS",
                  "unknown header keyword ':GRADIANS'"},
        Rejection{"ConflictingAngleUnits", ":DEGREES", ":DEGREES\n:RADIANS", ":RADIANS",
                  "both :DEGREES and :RADIANS declared"},
        Rejection{"NulByte", "ltibia 20", std::string("ltibia 2\0 0", 11), "ltibia 2",
                  "binary data (byte '\\x00') in a text file"},
        Rejection{"ControlByteInComment", "#!OML:ASF tiny.asf", "#!OML:ASF \x1b[2J", "#!OML",
                  "binary data (byte '\\x1b')"},
        Rejection{"NonTextBytes", "ltibia 20", "ltibia \xff\xfe", "ltibia \xff",
                  "expected a number, got '\\xff\\xfe'"}),
    [](const ::testing::TestParamInfo<Rejection>& info) { return info.param.name; });

TEST(AmcReaderTest, RejectsAnEmptyClip) {
  for (const std::string text : {"", "#!OML:ASF x\n:FULLY-SPECIFIED\n:DEGREES\n", "\n\n"}) {
    absl::StatusOr<Motion> motion = Parse(text);
    EXPECT_EQ(motion.status().code(), absl::StatusCode::kInvalidArgument) << motion.status();
    EXPECT_NE(motion.status().message().find("no frames"), std::string::npos) << motion.status();
  }
}

TEST(AmcReaderTest, RejectsRandomBinary) {
  std::mt19937 random(7);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(random());
  absl::StatusOr<Motion> motion = Parse(garbage);
  EXPECT_EQ(motion.status().code(), absl::StatusCode::kInvalidArgument) << motion.status();
}

TEST(AmcReaderTest, RandomEditsGiveAMotionOrALineNumberedError) {
  const std::string walk = ReadFileOrFail(TestDataPath("07_01.amc"));
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath("07.asf"));
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  std::mt19937 random(1213);
  for (int round = 0; round < 3000; ++round) {
    const bool tiny = round % 10 != 0;
    const std::string text = Mutate(tiny ? std::string(kTinyAmc) : walk, random, 1 + round % 4);
    absl::StatusOr<Motion> motion = ParseAmc(text, tiny ? TinySkeleton() : *skeleton, Options());
    if (motion.ok()) {
      EXPECT_GT(motion->frame_count(), 0);
      EXPECT_EQ(motion->values.size(),
                static_cast<std::size_t>(motion->frame_count()) * motion->channel_count);
      continue;
    }
    EXPECT_EQ(motion.status().code(), absl::StatusCode::kInvalidArgument) << motion.status();
    EXPECT_EQ(std::string(motion.status().message()).rfind(std::string(kSource) + ":", 0), 0u)
        << motion.status();
  }
}

TEST(AmcReaderTest, FrameCapIsResourceExhausted) {
  AmcReaderOptions options = Options();
  options.max_frames = 2;
  ExpectErrorAt(Parse(kTinyAmc, options).status(), absl::StatusCode::kResourceExhausted, kSource,
                LineOf(kTinyAmc, "3\nroot 21"), "more than the limit of 2 frames");
}

TEST(AmcReaderTest, LineCapIsResourceExhaustedEvenAcrossChunks) {
  AmcReaderOptions options = Options();
  options.max_line_length = 16;
  ExpectErrorAt(Parse(kTinyAmc, options).status(), absl::StatusCode::kResourceExhausted, kSource, 1,
                "line longer than the limit of 16 bytes");

  // A 1 MB line arriving in small chunks fails once it passes the cap, not at its end.
  AmcReader reader(TinySkeleton(), Options());
  ASSERT_TRUE(reader.Feed("1\nroot ").ok());
  const std::string piece(1000, '1');
  absl::Status status;
  int chunks = 0;
  while (status.ok() && chunks < 1000) {
    status = reader.Feed(piece);
    ++chunks;
  }
  ExpectErrorAt(status, absl::StatusCode::kResourceExhausted, kSource, 2,
                "line longer than the limit of 4096 bytes");
  EXPECT_EQ(chunks, 5);
}

TEST(AmcReaderTest, ByteCapIsResourceExhausted) {
  AmcReaderOptions options = Options();
  options.max_bytes = 60;
  absl::Status status = Parse(kTinyAmc, options).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted) << status;
  EXPECT_NE(status.message().find("exceeds the limit of 60 bytes"), std::string::npos) << status;
}

TEST(AmcReaderTest, FeedAfterFinishFails) {
  AmcReader reader(TinySkeleton(), Options());
  ASSERT_TRUE(reader.Feed(kTinyAmc).ok());
  ASSERT_TRUE(reader.Finish().ok());
  EXPECT_EQ(reader.Feed("4\n").code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(reader.Finish().status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(AmcReaderTest, MissingFileIsNotFound) {
  absl::StatusOr<Motion> motion = ReadAmcFile(TestDataPath("no-such-file.amc"), TinySkeleton());
  EXPECT_EQ(motion.status().code(), absl::StatusCode::kNotFound) << motion.status();
}

TEST(AmcReaderTest, FileErrorsNameThePath) {
  const std::string path = ::testing::TempDir() + "/amc_reader_test_bad.amc";
  {
    std::ofstream out(path, std::ios::binary);
    out << ReplaceOnce(kTinyAmc, "lfemur 17 18 19", "lfemur 17 18");
  }
  ExpectErrorAt(ReadAmcFile(path, TinySkeleton()).status(), absl::StatusCode::kInvalidArgument,
                path, LineOf(kTinyAmc, "lfemur 17 18 19"),
                "expected 3 values for segment 'lfemur', got 2");
  std::remove(path.c_str());
}

class ShippedClipTest : public ::testing::TestWithParam<ShippedClip> {
 protected:
  void SetUp() override {
    absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath(GetParam().asf));
    ASSERT_TRUE(skeleton.ok()) << skeleton.status();
    skeleton_ = *std::move(skeleton);
    text_ = ReadFileOrFail(TestDataPath(GetParam().amc));
  }
  Skeleton skeleton_;
  std::string text_;
};

TEST(AmcReaderTest, ShipsAWalkARunAndACrlfClip) {
  std::vector<std::string> names;
  for (const ShippedClip& clip : ShippedClips()) names.push_back(clip.amc);
  EXPECT_THAT(names, ::testing::IsSupersetOf({"07_01.amc", "09_01.amc", "131_07.amc"}));
}

TEST_P(ShippedClipTest, Has62ChannelsAndEveryFrame) {
  absl::StatusOr<Motion> motion = ReadAmcFile(TestDataPath(GetParam().amc), skeleton_);
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_EQ(motion->channel_count, 62);
  EXPECT_EQ(motion->frame_count(), CountBareIntegerLines(text_));
  EXPECT_GT(motion->frame_count(), 0);
  EXPECT_EQ(motion->values.size(), static_cast<std::size_t>(motion->frame_count()) * 62);
}

TEST_P(ShippedClipTest, RandomChunksGiveTheSameMatrix) {
  absl::StatusOr<Motion> whole = ParseAmc(text_, skeleton_);
  ASSERT_TRUE(whole.ok()) << whole.status();
  std::mt19937 random(20261213);
  for (int round = 0; round < 4; ++round) {
    // Mostly tiny chunks, some large, so that lines and CRLF pairs split at every position.
    std::uniform_int_distribution<std::size_t> small(1, 9), large(10, 20000);
    std::bernoulli_distribution pick_small(0.5);
    AmcReader reader(skeleton_);
    for (std::size_t pos = 0; pos < text_.size();) {
      const std::size_t size = pick_small(random) ? small(random) : large(random);
      ASSERT_TRUE(reader.Feed(std::string_view(text_).substr(pos, size)).ok());
      pos += size;
    }
    absl::StatusOr<Motion> chunked = reader.Finish();
    ASSERT_TRUE(chunked.ok()) << chunked.status();
    EXPECT_EQ(chunked->values, whole->values);
    EXPECT_EQ(chunked->channel_count, whole->channel_count);
  }
}

INSTANTIATE_TEST_SUITE_P(TestData, ShippedClipTest, ::testing::ValuesIn(ShippedClips()),
                         [](const ::testing::TestParamInfo<ShippedClip>& info) {
                           std::string name = info.param.amc.substr(0, info.param.amc.find('.'));
                           return "Clip" + name;
                         });

TEST(AmcReaderTest, FirstFrameOfWalkClipHasTheFileValues) {
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath("07.asf"));
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  absl::StatusOr<Motion> motion = ReadAmcFile(TestDataPath("07_01.amc"), *skeleton);
  ASSERT_TRUE(motion.ok()) << motion.status();
  const auto frames = motion->frames();
  EXPECT_THAT(std::vector<double>(frames.row(0).data(), frames.row(0).data() + 6),
              ElementsAre(8.87208, 15.7511, -31.7081, 5.5217, 4.9122, 3.70117));
  const int femur = skeleton->channel_offset[*skeleton->FindSegment("lfemur")];
  EXPECT_EQ(frames(0, femur), 24.5842);
  EXPECT_EQ(frames(0, femur + 2), -22.1071);
  const int toes = skeleton->channel_offset[*skeleton->FindSegment("ltoes")];
  EXPECT_EQ(frames(0, toes), -22.0517);
}

TEST(AmcReaderTest, CrlfClipMatchesItsLfCopy) {
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath("131.asf"));
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  const std::string crlf = ReadFileOrFail(TestDataPath("131_07.amc"));
  ASSERT_NE(crlf.find("\r\n"), std::string::npos);
  std::string lf;
  for (char c : crlf) {
    if (c != '\r') lf += c;
  }
  absl::StatusOr<Motion> a = ParseAmc(crlf, *skeleton);
  absl::StatusOr<Motion> b = ParseAmc(lf, *skeleton);
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(a->values, b->values);
}

}  // namespace
}  // namespace motionq
