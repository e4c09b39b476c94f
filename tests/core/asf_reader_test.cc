#include "core/asf_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "tests/core/acclaim_test_util.h"

namespace motionq {
namespace {

using ::motionq::testing::ExpectErrorAt;
using ::motionq::testing::kTinyAsf;
using ::motionq::testing::LineOf;
using ::motionq::testing::Mutate;
using ::motionq::testing::ReadFileOrFail;
using ::motionq::testing::ReplaceOnce;
using ::motionq::testing::TestDataPath;
using ::testing::ElementsAre;
using ::testing::Pair;

constexpr char kSource[] = "tiny.asf";

AsfReaderOptions Options() {
  AsfReaderOptions options;
  options.source_name = kSource;
  return options;
}

absl::StatusOr<Skeleton> Parse(const std::string& text) { return ParseAsf(text, Options()); }

TEST(AsfReaderTest, ParsesEveryField) {
  absl::StatusOr<Skeleton> skeleton = Parse(kTinyAsf);
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  EXPECT_EQ(skeleton->version, "1.10");
  EXPECT_EQ(skeleton->name, "TINY");
  EXPECT_EQ(skeleton->units.mass, 1.0);
  EXPECT_EQ(skeleton->units.length, 0.45);
  EXPECT_EQ(skeleton->units.angle, AngleUnit::kDegrees);
  EXPECT_EQ(skeleton->documentation, "first line of notes\nsecond line");
  EXPECT_EQ(skeleton->root_axis_order, "XYZ");
  ASSERT_EQ(skeleton->segments.size(), 4u);
  const Segment& root = skeleton->segments[0];
  EXPECT_EQ(root.name, "root");
  EXPECT_EQ(root.parent, -1);
  EXPECT_THAT(root.dofs, ElementsAre(Dof::kTx, Dof::kTy, Dof::kTz, Dof::kRx, Dof::kRy, Dof::kRz));
  EXPECT_THAT(root.children, ElementsAre(1));
  const Segment& femur = skeleton->segments[2];
  EXPECT_EQ(femur.name, "lfemur");
  EXPECT_EQ(femur.id, 2);
  EXPECT_THAT(femur.direction, ElementsAre(0.34, -0.94, 0.0));
  EXPECT_EQ(femur.length, 6.9);
  EXPECT_THAT(femur.axis, ElementsAre(0.0, 0.0, 20.0));
  EXPECT_EQ(femur.axis_order, "XYZ");
  EXPECT_THAT(femur.dofs, ElementsAre(Dof::kRx, Dof::kRy, Dof::kRz));
  EXPECT_THAT(femur.limits, ElementsAre(Pair(-160.0, 20.0), Pair(-70.0, 70.0), Pair(-60.0, 70.0)));
  EXPECT_EQ(femur.parent, 1);
  EXPECT_THAT(femur.children, ElementsAre(3));
  EXPECT_TRUE(skeleton->segments[1].dofs.empty());
  EXPECT_TRUE(skeleton->segments[1].limits.empty());
}

TEST(AsfReaderTest, ChannelLayoutIsRootThenBonesInBonedataOrder) {
  absl::StatusOr<Skeleton> skeleton = Parse(kTinyAsf);
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  ASSERT_EQ(skeleton->channel_count(), 10);
  EXPECT_THAT(skeleton->channel_offset, ElementsAre(0, 6, 6, 9, 10));
  EXPECT_EQ(skeleton->channels[0].segment, 0);
  EXPECT_EQ(skeleton->channels[0].dof, Dof::kTx);
  EXPECT_EQ(skeleton->channels[6].segment, 2);
  EXPECT_EQ(skeleton->channels[8].dof, Dof::kRz);
  EXPECT_EQ(skeleton->channels[9].segment, 3);
}

TEST(AsfReaderTest, CrlfCommasCaseAndCommentsReadTheSame) {
  std::string text = kTinyAsf;
  text = ReplaceOnce(text, "    lfemur ltibia", "    LFemur LTIBIA  # knee");
  text = ReplaceOnce(text, "limits (-10.0 170.0)", "LIMITS (-10.0, 170.0)");
  text = ReplaceOnce(text, ":bonedata", ":BONEDATA");
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  absl::StatusOr<Skeleton> plain = Parse(kTinyAsf);
  absl::StatusOr<Skeleton> variant = Parse(crlf);
  ASSERT_TRUE(plain.ok()) << plain.status();
  ASSERT_TRUE(variant.ok()) << variant.status();
  EXPECT_EQ(variant->documentation, plain->documentation);
  ASSERT_EQ(variant->segments.size(), plain->segments.size());
  for (std::size_t s = 0; s < plain->segments.size(); ++s) {
    EXPECT_EQ(variant->segments[s].name, plain->segments[s].name);
    EXPECT_EQ(variant->segments[s].parent, plain->segments[s].parent);
    EXPECT_EQ(variant->segments[s].dofs, plain->segments[s].dofs);
    EXPECT_EQ(variant->segments[s].limits, plain->segments[s].limits);
  }
  EXPECT_EQ(variant->channel_offset, plain->channel_offset);
}

TEST(AsfReaderTest, LimitsMayBeUnbounded) {
  absl::StatusOr<Skeleton> skeleton =
      Parse(ReplaceOnce(kTinyAsf, "limits (-10.0 170.0)", "limits (-inf inf)"));
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  EXPECT_TRUE(std::isinf(skeleton->segments[3].limits[0].first));
  EXPECT_LT(skeleton->segments[3].limits[0].first, 0);
  EXPECT_TRUE(std::isinf(skeleton->segments[3].limits[0].second));
}

TEST(AsfReaderTest, RadiansAndLengthDof) {
  std::string text = ReplaceOnce(kTinyAsf, "angle deg", "angle rad");
  text = ReplaceOnce(text, "    dof rx\n    limits (-10.0 170.0)",
                     "    dof rx l\n    limits (-10.0 170.0) (0 10)");
  absl::StatusOr<Skeleton> skeleton = Parse(text);
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  EXPECT_EQ(skeleton->units.angle, AngleUnit::kRadians);
  EXPECT_THAT(skeleton->segments[3].dofs, ElementsAre(Dof::kRx, Dof::kLength));
  EXPECT_EQ(skeleton->channel_count(), 11);
}

TEST(AsfReaderTest, ShippedSkeletonsHave62Channels) {
  for (const char* name : {"07.asf", "09.asf", "16.asf", "131.asf"}) {
    SCOPED_TRACE(name);
    absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath(name));
    ASSERT_TRUE(skeleton.ok()) << skeleton.status();
    EXPECT_EQ(skeleton->channel_count(), 62);
    EXPECT_EQ(skeleton->segments.size(), 31u);
    EXPECT_EQ(skeleton->name, "VICON");
    EXPECT_EQ(skeleton->units.length, 0.45);
    std::optional<int> femur = skeleton->FindSegment("lfemur");
    ASSERT_TRUE(femur.has_value());
    EXPECT_EQ(skeleton->segments[*femur].limits.size(), 3u);
  }
}

TEST(AsfReaderTest, CrlfSkeletonMatchesItsLfCopy) {
  std::string crlf = ReadFileOrFail(TestDataPath("16.asf"));
  ASSERT_NE(crlf.find("\r\n"), std::string::npos);
  std::string lf;
  for (char c : crlf) {
    if (c != '\r') lf += c;
  }
  absl::StatusOr<Skeleton> a = ParseAsf(crlf);
  absl::StatusOr<Skeleton> b = ParseAsf(lf);
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  ASSERT_EQ(a->segments.size(), b->segments.size());
  for (std::size_t s = 0; s < a->segments.size(); ++s) {
    EXPECT_EQ(a->segments[s].name, b->segments[s].name);
    EXPECT_EQ(a->segments[s].direction, b->segments[s].direction);
    EXPECT_EQ(a->segments[s].limits, b->segments[s].limits);
  }
}

TEST(AsfReaderTest, MissingFileIsNotFound) {
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath("no-such-file.asf"));
  EXPECT_EQ(skeleton.status().code(), absl::StatusCode::kNotFound) << skeleton.status();
  EXPECT_NE(skeleton.status().message().find("no-such-file.asf"), std::string::npos);
}

TEST(AsfReaderTest, FileErrorsNameThePath) {
  const std::string path = TestDataPath("07_01.amc");  // not an ASF
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(path);
  ExpectErrorAt(skeleton.status(), absl::StatusCode::kInvalidArgument, path, 2,
                "unknown section ':FULLY-SPECIFIED'");
}

// One test per rejection rule: the status names the line, and no skeleton comes back.
struct Rejection {
  std::string name;
  std::string from;     // replaced in kTinyAsf ...
  std::string to;       // ... by this
  std::string line_of;  // the error is on the line where this text starts (after replacing)
  std::string fragment;
};

class AsfRejectionTest : public ::testing::TestWithParam<Rejection> {};

TEST_P(AsfRejectionTest, NamesTheLine) {
  const Rejection& rejection = GetParam();
  const std::string text = ReplaceOnce(kTinyAsf, rejection.from, rejection.to);
  const int line = LineOf(text, rejection.line_of);
  ASSERT_GT(line, 0) << rejection.line_of;
  absl::StatusOr<Skeleton> skeleton = Parse(text);
  ASSERT_FALSE(skeleton.ok());
  ExpectErrorAt(skeleton.status(), absl::StatusCode::kInvalidArgument, kSource, line,
                rejection.fragment);
}

INSTANTIATE_TEST_SUITE_P(
    Rules, AsfRejectionTest,
    ::testing::Values(
        Rejection{"UnparsableNumber", "length 6.9", "length 6.9x", "length 6.9x",
                  "expected a number, got '6.9x'"},
        Rejection{"NaN", "direction 0.34 -0.94 0\n     length 6.9",
                  "direction 0.34 nan 0\n     length 6.9", "direction 0.34 nan",
                  "expected a finite number, got 'nan'"},
        Rejection{"Infinity", "position 0 0 0", "position 0 inf 0", "position 0 inf",
                  "expected a finite number"},
        Rejection{"MissingVectorComponent", "orientation 0 0 0", "orientation 0 0",
                  "orientation 0 0", "expected a number, got end of line"},
        Rejection{"DuplicateBone", "name ltibia", "name LFEMUR", "  begin\n     id 3",
                  "duplicate bone 'LFEMUR'"},
        Rejection{"BoneNamedRoot", "name lhipjoint", "name root", "  begin\n     id 1",
                  "duplicate bone 'root'"},
        Rejection{"DuplicateId", "id 3", "id 2", "  begin\n     id 2\n     name ltibia",
                  "reuses id 2"},
        Rejection{"UndefinedBoneInHierarchy", "lfemur ltibia\n", "lfemur ltibia lfoot\n",
                  "lfemur ltibia lfoot", "undefined bone 'lfoot'"},
        Rejection{"UndefinedParentInHierarchy", "lfemur ltibia\n", "lknee ltibia\n", "lknee ltibia",
                  "undefined bone 'lknee'"},
        Rejection{"TwoParents", "lfemur ltibia\n", "lfemur ltibia\n    lhipjoint ltibia\n",
                  "lhipjoint ltibia", "bone 'ltibia' has two parents"},
        Rejection{"Cycle", "lhipjoint lfemur\n    lfemur ltibia\n",
                  "lfemur ltibia\n    ltibia lfemur\n", "ltibia lfemur",
                  "hierarchy cycle through bone 'lfemur'"},
        Rejection{"SelfParent", "lfemur ltibia\n", "lfemur ltibia\n    lhipjoint lhipjoint\n",
                  "lhipjoint lhipjoint", "is its own parent"},
        Rejection{"RootAsChild", "lfemur ltibia\n", "lfemur ltibia root\n", "lfemur ltibia root",
                  "root cannot be a child"},
        Rejection{"BoneWithoutParent", "    lfemur ltibia\n", "", "  begin\n     id 3",
                  "bone 'ltibia' has no parent"},
        Rejection{"TooFewLimits", "           (-60.0 70.0)\n", "", "limits (-160.0 20.0)",
                  "limits: expected 3 (min max) pairs for dof rx ry rz, got 4 values"},
        Rejection{"TooManyLimits", "limits (-10.0 170.0)", "limits (-10.0 170.0) (0 1)",
                  "limits (-10.0 170.0) (0 1)", "expected 1 (min max) pair for dof rx"},
        Rejection{"OddLimits", "limits (-10.0 170.0)", "limits (-10.0)", "limits (-10.0)",
                  "got 1 value"},
        Rejection{"LimitsWithoutDof", "    dof rx\n", "", "limits (-10.0 170.0)",
                  "expected 0 (min max) pairs for dof (none)"},
        Rejection{"NaNLimit", "(-70.0 70.0)", "(-70.0 nan)", "(-70.0 nan)",
                  "limits: expected a finite number, got 'nan'"},
        Rejection{"UnknownDof", "dof rx ry rz", "dof rx ry rw", "dof rx ry rw",
                  "expected a dof (rx ry rz tx ty tz l), got 'rw'"},
        Rejection{"RepeatedDof", "dof rx ry rz", "dof rx ry rx", "dof rx ry rx",
                  "dof rx listed twice"},
        Rejection{"BadRootOrder", "order TX TY TZ RX RY RZ", "order TX TY TZ RX RY L", "order TX",
                  "expected a dof (tx ty tz rx ry rz), got 'L'"},
        Rejection{"BadAxisOrder", "axis 0 0 20 XYZ", "axis 0 0 20 XYW", "axis 0 0 20 XYW",
                  "expected an axis order such as XYZ, got 'XYW'"},
        Rejection{"UnknownBoneField", "length 7.4", "lenght 7.4", "lenght 7.4",
                  "unknown bone field 'lenght'"},
        Rejection{"FieldTwice", "length 7.4", "length 7.4\n     length 7.5", "length 7.5",
                  "bone field 'length' given twice"},
        Rejection{"MissingName", "     name ltibia\n", "", "  begin\n     id 3",
                  "bone block has no 'name'"},
        Rejection{"MissingDirection", "     direction 0.6 -0.6 0.3\n", "", "  begin\n     id 1",
                  "bone 'lhipjoint' has no 'direction'"},
        Rejection{"UnclosedBone", "    limits (-10.0 170.0)\n  end\n", "    limits (-10.0 170.0)\n",
                  "  begin\n     id 3", "bone block is not closed by 'end'"},
        Rejection{"NestedBegin", "     id 2\n", "  begin\n     id 2\n", "  begin\n     id 2",
                  "'begin' inside the bone block"},
        Rejection{"DataOutsideBone", "  begin\n     id 1\n", "  id 1\n", "  id 1",
                  "expected 'begin' of a bone block, got 'id'"},
        Rejection{"UnclosedHierarchy", "    lfemur ltibia\n  end\n", "    lfemur ltibia\n",
                  ":hierarchy", ":hierarchy block is not closed by 'end'"},
        Rejection{"HierarchyWithoutBegin", ":hierarchy\n  begin\n", ":hierarchy\n",
                  "root lhipjoint", "expected 'begin' of the hierarchy, got 'root'"},
        Rejection{"UnknownSection", ":documentation", ":documentaton", ":documentaton",
                  "unknown section ':documentaton'"},
        Rejection{"DuplicateSection", ":name TINY", ":name TINY\n:root", ":root\n   order",
                  "duplicate section :root (first at line 4)"},
        Rejection{"DataBeforeSection", "# a small skeleton", "hello", "hello",
                  "expected a section keyword"},
        Rejection{"UnknownUnit", "mass 1.0", "weight 1.0", "weight 1.0", "unknown unit 'weight'"},
        Rejection{"BadAngleUnit", "angle deg", "angle grad", "angle grad",
                  "expected angle unit deg or rad, got 'grad'"},
        Rejection{"BadBoneId", "id 3", "id three", "id three",
                  "expected a bone id (a non-negative integer), got 'three'"},
        Rejection{"NulByte", "length 7.4", std::string("length 7.4\0", 11), "length 7.4",
                  "binary data (byte '\\x00')"},
        Rejection{"ControlByte", "name ltibia", "name lt\x01ibia", "name lt", "binary data"}),
    [](const ::testing::TestParamInfo<Rejection>& info) { return info.param.name; });

TEST(AsfReaderTest, RandomEditsGiveASkeletonOrALineNumberedError) {
  const std::string cmu = ReadFileOrFail(TestDataPath("16.asf"));
  std::mt19937 random(1213);
  for (int round = 0; round < 3000; ++round) {
    const std::string text =
        Mutate(round % 2 == 0 ? std::string(kTinyAsf) : cmu, random, 1 + round % 4);
    absl::StatusOr<Skeleton> skeleton = Parse(text);
    if (skeleton.ok()) {
      EXPECT_EQ(skeleton->channel_offset.size(), skeleton->segments.size() + 1);
      EXPECT_EQ(skeleton->channel_offset.back(), skeleton->channel_count());
      continue;
    }
    EXPECT_EQ(skeleton.status().code(), absl::StatusCode::kInvalidArgument) << skeleton.status();
    EXPECT_EQ(std::string(skeleton.status().message()).rfind(std::string(kSource) + ":", 0), 0u)
        << skeleton.status();
  }
}

TEST(AsfReaderTest, RejectsMissingRoot) {
  std::string text = ReplaceOnce(kTinyAsf,
                                 ":root\n   order TX TY TZ RX RY RZ\n   axis XYZ\n   position 0 0 "
                                 "0\n   orientation 0 0 0\n",
                                 "");
  absl::StatusOr<Skeleton> skeleton = Parse(text);
  ASSERT_FALSE(skeleton.ok());
  EXPECT_EQ(skeleton.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(skeleton.status().message().find("missing :root section"), std::string::npos);
}

TEST(AsfReaderTest, CapsAreResourceExhausted) {
  AsfReaderOptions options = Options();
  options.max_bones = 2;
  ExpectErrorAt(ParseAsf(kTinyAsf, options).status(), absl::StatusCode::kResourceExhausted, kSource,
                LineOf(kTinyAsf, "  begin\n     id 3"), "more than the limit of 2 bones");

  options = Options();
  options.max_line_length = 20;
  int first_long_line = 0;
  for (int line = 1, length = 0; const char c : std::string_view(kTinyAsf)) {
    if (c != '\n') {
      ++length;
      continue;
    }
    if (length > 20 && first_long_line == 0) first_long_line = line;
    ++line;
    length = 0;
  }
  ExpectErrorAt(ParseAsf(kTinyAsf, options).status(), absl::StatusCode::kResourceExhausted, kSource,
                first_long_line, "line longer than the limit of 20 bytes");

  options = Options();
  options.max_bytes = 100;
  absl::Status too_big = ParseAsf(kTinyAsf, options).status();
  EXPECT_EQ(too_big.code(), absl::StatusCode::kResourceExhausted) << too_big;
  EXPECT_NE(too_big.message().find("over the limit of 100"), std::string::npos) << too_big;
}

TEST(AsfReaderTest, ManyBonesAreCappedBeforeTheirHierarchyIsRead) {
  std::string text = ":root\n order TX TY TZ RX RY RZ\n:bonedata\n";
  for (int i = 0; i < 300; ++i) {
    text += " begin\n id " + std::to_string(i + 1) + "\n name b" + std::to_string(i) +
            "\n direction 1 0 0\n length 1\n axis 0 0 0 XYZ\n end\n";
  }
  absl::StatusOr<Skeleton> skeleton = Parse(text);
  ExpectErrorAt(skeleton.status(), absl::StatusCode::kResourceExhausted, kSource,
                LineOf(text, " begin\n id 257\n"), "more than the limit of 256 bones");
}

}  // namespace
}  // namespace motionq
