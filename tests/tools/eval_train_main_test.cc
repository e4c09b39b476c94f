// Runs the built motionq-eval and motionq-train on the shipped sample clips: their flags (old
// spellings included), their outputs and their errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/codebook_file.h"
#include "nlohmann/json.hpp"
#include "tests/testing/files.h"
#include "tests/testing/subprocess.h"
#include "tests/testing/temp_dir.h"

namespace motionq {
namespace {

using ::testing::HasSubstr;

// Six shipped clips in three categories.
constexpr char kLabels[] =
    "# clip\tcategory\tskeleton\n"
    "07_01.amc\twalk\t07.asf\n"
    "07_02.amc\twalk\t07.asf\n"
    "09_01.amc\trun\t09.asf\n"
    "16_35.amc\trun\t16.asf\n"
    "141_01.amc\trun\t07.asf\n"
    "131_07.amc\tjump\t131.asf\n";

class EvalTrainMainTest : public ::testing::Test {
 protected:
  void SetUp() override { testing::WriteFileOrFail(dir_.File("labels.tsv"), kLabels); }
  std::string Data() const { return std::string(MOTIONQ_TEST_DATA_DIR); }

  testing::TempDir dir_;
};

TEST_F(EvalTrainMainTest, EvalTakesOldSpellingsAndWritesItsFiguresAsJson) {
  const testing::ProcessResult result =
      testing::RunBinary("motionq-eval", {"--labels", dir_.File("labels.tsv"), "--data", Data(),
                                          "--json", dir_.File("figures.json"), "--metric", "chi2",
                                          "--rerank_candidates", "4", "--corner_start=false",
                                          "--restarts", "1", "--show_errors", "--seeds", "1,2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("6 clips, 3 categories"));
  EXPECT_THAT(result.out, HasSubstr("metric chi-square, rerank dtw-features (4 candidates"));
  const nlohmann::json figures =
      nlohmann::json::parse(testing::ReadFileOrFail(dir_.File("figures.json")));
  EXPECT_EQ(figures["runs"], 2);
  EXPECT_EQ(figures["configuration"]["metric"], "chi-square");
  EXPECT_EQ(figures["configuration"]["rerank_candidates"], 4);
  EXPECT_EQ(figures["configuration"]["restarts"], 1);
  EXPECT_EQ(figures["configuration"]["seeds"], "1,2");
  ASSERT_EQ(figures["categories"].size(), 3u);
  EXPECT_EQ(figures["categories"][0]["name"], "walk");
  EXPECT_EQ(figures["categories"][0]["clips"], 2);
  EXPECT_EQ(figures["per_seed"].size(), 2u);
  const double accuracy = figures["accuracy"];
  EXPECT_GE(accuracy, 0.0);
  EXPECT_LE(accuracy, 1.0);
}

TEST_F(EvalTrainMainTest, TrainWritesACodebookTheReaderTakes) {
  const std::string out = dir_.File("codebook.pb");
  const testing::ProcessResult result =
      testing::RunBinary("motionq-train", {"--data", Data(), "--fallback_skeleton", "07.asf",
                                           "--out", out, "--restarts", "1", "--seed", "3"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("6 clips"));
  EXPECT_THAT(result.out, HasSubstr("seed 3, 1 restarts"));
  absl::StatusOr<Codebook> codebook = ReadCodebookFile(out);
  ASSERT_TRUE(codebook.ok()) << codebook.status();
  EXPECT_EQ(codebook->summary().clip_count, 6);
  EXPECT_EQ(codebook->summary().seed, 3u);
}

TEST_F(EvalTrainMainTest, BadFlagsExitTwoNamingTheFlag) {
  const struct {
    const char* binary;
    std::vector<std::string> args;
    const char* message;
  } cases[] = {
      {"motionq-eval", {"--data", "d"}, "--labels is required"},
      {"motionq-eval",
       {"--labels", "l", "--data", "d", "--metric", "cosine"},
       "--metric: expected l1, l2, chi-square or intersection, got \"cosine\""},
      {"motionq-eval",
       {"--labels", "l", "--data", "d", "--band", "2"},
       "--band: expected a number from 0 to 1, got \"2\""},
      {"motionq-eval",
       {"--labels", "l", "--data", "d", "--variant", "wobbly"},
       "--variant: unknown feature variant 'wobbly'"},
      {"motionq-train",
       {"--data", "d", "--out", "o", "--covariance", "full"},
       "--covariance: expected isotropic or diagonal, got \"full\""},
      {"motionq-train",
       {"--data", "d", "--out", "o", "--restarts", "many"},
       "--restarts: expected an integer from 0 to 1000, got \"many\""},
      {"motionq-train", {"--data", "d", "--out", "o", "--frobnicate"}, "unknown flag --frobnicate"},
  };
  for (const auto& c : cases) {
    const testing::ProcessResult result = testing::RunBinary(c.binary, c.args);
    EXPECT_EQ(result.exit_code, 2) << c.binary << " " << ::testing::PrintToString(c.args);
    EXPECT_THAT(result.err, HasSubstr(c.message)) << c.binary;
  }
}

// `text` with every run of spaces and line breaks as one space: help text wraps anywhere.
std::string Unwrapped(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool space = c == ' ' || c == '\n';
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : c;
  }
  return out;
}

TEST_F(EvalTrainMainTest, HelpNamesTheOldSpellingsStillAccepted) {
  const testing::ProcessResult eval = testing::RunBinary("motionq-eval", {"--help"});
  EXPECT_EQ(eval.exit_code, 0);
  const std::string eval_help = Unwrapped(eval.out);
  EXPECT_THAT(eval_help, HasSubstr("--rerank-candidates N"));
  EXPECT_THAT(eval_help, HasSubstr("old spelling --rerank_candidates still accepted"));
  EXPECT_THAT(eval_help, HasSubstr("old spelling --corner_start still accepted"));
  EXPECT_THAT(eval_help, HasSubstr("chi2 for chi-square"));
  const testing::ProcessResult train = testing::RunBinary("motionq-train", {"--help"});
  EXPECT_EQ(train.exit_code, 0);
  EXPECT_THAT(Unwrapped(train.out), HasSubstr("old spelling --fallback_skeleton still accepted"));
}

}  // namespace
}  // namespace motionq
