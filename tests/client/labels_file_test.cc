// The labels file of upload-dir and export-dir: every column, the shorter forms, errors naming
// file and line, and what cannot be written.
#include "client/cli/labels_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/client/cli_test_util.h"

namespace motionq::cli {
namespace {

using client::testing::TempDir;

absl::StatusOr<std::map<std::string, LabelEntry>> ReadText(const std::string& text) {
  TempDir dir;
  const std::string path = (dir.path() / "labels.tsv").string();
  std::ofstream(path) << text;
  return ReadLabelsFile(path);
}

TEST(LabelsFileTest, ReadsEveryColumnAndTheShorterForms) {
  auto labels = ReadText(
      "# comment\r\n"
      "\n"
      "a.amc\twalk\r\n"
      "b.amc\trun\tb.asf\n"
      "c.amc\tjump\t\t60\t\tk=v\tempty=\tx=y=z\n"
      "d.amc\t\t\t\tsubject 4\n");
  ASSERT_TRUE(labels.ok()) << labels.status();
  ASSERT_EQ(labels->size(), 4u);
  const LabelEntry& a = labels->at("a.amc");
  EXPECT_EQ(a.label, "walk");
  EXPECT_EQ(a.skeleton, "");
  EXPECT_FALSE(a.fps.has_value());
  EXPECT_FALSE(a.subject.has_value());
  EXPECT_EQ(labels->at("b.amc").skeleton, "b.asf");
  const LabelEntry& c = labels->at("c.amc");
  EXPECT_EQ(c.fps, 60);
  EXPECT_EQ(c.subject, "");
  const std::vector<std::pair<std::string, std::string>> tags = {
      {"k", "v"}, {"empty", ""}, {"x", "y=z"}};
  EXPECT_EQ(c.tags, tags);
  EXPECT_EQ(labels->at("d.amc").subject, "subject 4");
  EXPECT_FALSE(labels->at("d.amc").fps.has_value());
}

TEST(LabelsFileTest, ErrorsNameTheFileAndLine) {
  struct Case {
    const char* text;
    const char* message;
  };
  for (const Case& c : {Case{"a.amc\n", ":1: expected CLIP<TAB>LABEL"},
                        Case{"# x\n\ta\n", ":2: expected CLIP<TAB>LABEL"},
                        Case{"a.amc\tx\t\tfast\n", ":1: FPS: expected a frame rate"},
                        Case{"a.amc\tx\t\t0\n", ":1: FPS: expected a frame rate"},
                        Case{"a.amc\tx\t\t\ts\tnovalue\n", ":1: field 6: expected a tag KEY=VALUE"},
                        Case{"a.amc\tx\t\t\ts\t=v\n", ":1: field 6: expected a tag"},
                        Case{"a.amc\tx\na.amc\ty\n", ":2: clip a.amc is listed twice"}}) {
    auto labels = ReadText(c.text);
    EXPECT_EQ(labels.status().code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_NE(labels.status().message().find(c.message), absl::string_view::npos)
        << c.text << " -> " << labels.status();
  }
  EXPECT_EQ(ReadLabelsFile("/nonexistent/labels.tsv").status().code(), absl::StatusCode::kNotFound);
}

TEST(LabelsFileTest, WrittenLinesReadBackAndUnwritableFieldsAreRefused) {
  const LabelEntry entry{"walk", "skeleton-2.asf", 59.94, "", {{"note", "a=b"}, {"k", ""}}};
  auto line = FormatLabelsLine("07_01.amc", entry);
  ASSERT_TRUE(line.ok()) << line.status();
  EXPECT_EQ(*line, "07_01.amc\twalk\tskeleton-2.asf\t59.94\t\tnote=a=b\tk=\n");
  auto back = ReadText(*line);
  ASSERT_TRUE(back.ok()) << back.status();
  const LabelEntry& read = back->at("07_01.amc");
  EXPECT_EQ(read.label, entry.label);
  EXPECT_EQ(read.skeleton, entry.skeleton);
  EXPECT_EQ(read.fps, entry.fps);
  EXPECT_EQ(read.subject, entry.subject);
  EXPECT_EQ(read.tags, entry.tags);

  for (const LabelEntry& bad :
       {LabelEntry{"two\tfields", "", 120, "", {}}, LabelEntry{"x", "", 120, "line\nbreak", {}},
        LabelEntry{"x", "", 120, "", {{"a=b", "c"}}},
        LabelEntry{"x", "", 120, "", {{"k", "v\r"}}}}) {
    EXPECT_EQ(FormatLabelsLine("c.amc", bad).status().code(), absl::StatusCode::kInvalidArgument);
  }
  EXPECT_FALSE(FormatLabelsLine("#c.amc", entry).ok());
  EXPECT_FALSE(FormatLabelsLine("", entry).ok());
}

}  // namespace
}  // namespace motionq::cli
