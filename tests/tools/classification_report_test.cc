// Scores, their combination over runs and both layouts, on cases small enough to check by hand.
#include "tools/classification_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nlohmann/json.hpp"

namespace motionq::tools {
namespace {

using ::testing::DoubleNear;
using ::testing::HasSubstr;

const std::vector<std::string> kCategories = {"a", "b", "c"};
const std::vector<int> kTruth = {0, 0, 0, 1, 1, 2};
// Clip 2 taken for b, clip 4 for a, clip 5 left without a prediction (-1).
const std::vector<int> kPredicted = {0, 0, 1, 1, 0, -1};

TEST(ClassificationReportTest, ScoresEachCategoryAndAveragesThemUnweighted) {
  const ClassificationReport report = Score(kCategories, kTruth, kPredicted);
  ASSERT_EQ(report.categories.size(), 3u);
  // a: predicted for clips 0, 1, 4, right for 0 and 1, of its 3 clips.
  EXPECT_EQ(report.categories[0].name, "a");
  EXPECT_EQ(report.categories[0].clips, 3);
  EXPECT_DOUBLE_EQ(report.categories[0].precision, 2.0 / 3);
  EXPECT_DOUBLE_EQ(report.categories[0].recall, 2.0 / 3);
  // b: predicted for clips 2 and 3, right for 3, of its 2 clips.
  EXPECT_EQ(report.categories[1].clips, 2);
  EXPECT_DOUBLE_EQ(report.categories[1].precision, 0.5);
  EXPECT_DOUBLE_EQ(report.categories[1].recall, 0.5);
  // c: never predicted (precision 0, not NaN), its one clip missed.
  EXPECT_EQ(report.categories[2].clips, 1);
  EXPECT_EQ(report.categories[2].precision, 0);
  EXPECT_EQ(report.categories[2].recall, 0);
  // (2/3 + 1/2 + 0) / 3, each category counting once whatever its size.
  EXPECT_DOUBLE_EQ(report.average_precision, 7.0 / 18);
  EXPECT_DOUBLE_EQ(report.average_recall, 7.0 / 18);
  EXPECT_DOUBLE_EQ(report.accuracy, 0.5);  // 3 of 6
}

TEST(ClassificationReportTest, NoClipsScoreZeroAccuracy) {
  EXPECT_EQ(Score(kCategories, {}, {}).accuracy, 0);
}

TEST(ClassificationReportTest, CombineAveragesRunsAndReportsTheirSpread) {
  const MultiRunReport combined =
      Combine({Score(kCategories, kTruth, kPredicted), Score(kCategories, kTruth, kTruth)});
  ASSERT_EQ(combined.runs.size(), 2u);
  EXPECT_DOUBLE_EQ(combined.mean.average_precision, (7.0 / 18 + 1) / 2);
  EXPECT_DOUBLE_EQ(combined.mean.average_recall, (7.0 / 18 + 1) / 2);
  EXPECT_DOUBLE_EQ(combined.mean.accuracy, 0.75);
  EXPECT_DOUBLE_EQ(combined.precision_spread, 1 - 7.0 / 18);
  EXPECT_DOUBLE_EQ(combined.recall_spread, 1 - 7.0 / 18);
  EXPECT_DOUBLE_EQ(combined.accuracy_spread, 0.5);
  ASSERT_EQ(combined.mean.categories.size(), 3u);
  EXPECT_DOUBLE_EQ(combined.mean.categories[0].precision, (2.0 / 3 + 1) / 2);
  EXPECT_DOUBLE_EQ(combined.mean.categories[2].recall, 0.5);
  EXPECT_EQ(combined.mean.categories[1].clips, 2);
}

TEST(ClassificationReportTest, JsonHoldsTheFiguresRoundedToSixDecimals) {
  const MultiRunReport combined =
      Combine({Score(kCategories, kTruth, kPredicted), Score(kCategories, kTruth, kTruth)});
  const nlohmann::json json =
      nlohmann::json::parse(FormatJson(combined, {{"method", "kmeans3"}, {"k", 1}}));
  EXPECT_EQ(json["average_precision"], 0.694444);  // 25/36
  EXPECT_EQ(json["average_recall"], 0.694444);
  EXPECT_EQ(json["accuracy"], 0.75);
  EXPECT_EQ(json["runs"], 2);
  EXPECT_EQ(json["spread"]["average_precision"], 0.611111);  // 11/18
  EXPECT_EQ(json["spread"]["accuracy"], 0.5);
  EXPECT_EQ(json["configuration"]["method"], "kmeans3");
  EXPECT_EQ(json["configuration"]["k"], 1);
  ASSERT_EQ(json["categories"].size(), 3u);
  EXPECT_EQ(json["categories"][0]["name"], "a");
  EXPECT_EQ(json["categories"][0]["clips"], 3);
  EXPECT_EQ(json["categories"][0]["precision"], 0.833333);  // 5/6
  ASSERT_EQ(json["per_seed"].size(), 2u);
  EXPECT_EQ(json["per_seed"][0]["average_precision"], 0.388889);  // 7/18
  EXPECT_EQ(json["per_seed"][0]["accuracy"], 0.5);
  EXPECT_EQ(json["per_seed"][1]["accuracy"], 1);
}

TEST(ClassificationReportTest, JsonKeepsNamesThatAreNotUtf8Readable) {
  const MultiRunReport combined = Combine({Score({"caf\xe9"}, {0}, {0})});
  const nlohmann::json json = nlohmann::json::parse(FormatJson(combined, {}));
  EXPECT_EQ(json["categories"][0]["name"], "caf\xef\xbf\xbd");  // U+FFFD for the stray byte
}

TEST(ClassificationReportTest, TableListsCategoriesAveragesAndEachSeed) {
  const MultiRunReport combined =
      Combine({Score(kCategories, kTruth, kPredicted), Score(kCategories, kTruth, kTruth)});
  const std::string table = FormatTable(combined, "kmeans3 on dev", {7, 8});
  EXPECT_THAT(table, HasSubstr("kmeans3 on dev\n"));
  EXPECT_THAT(table, HasSubstr("1    a                         3     0.8333     0.8333\n"));
  EXPECT_THAT(table, HasSubstr("     average                         0.6944     0.6944\n"));
  EXPECT_THAT(table, HasSubstr("overall accuracy 0.7500\n"));
  EXPECT_THAT(table, HasSubstr("mean over 2 seeds; spread (max - min): precision 0.6111"));
  EXPECT_THAT(table, HasSubstr("seed 7: precision 0.3889 recall 0.3889 accuracy 0.5000\n"));
  EXPECT_THAT(table, HasSubstr("seed 8: precision 1.0000 recall 1.0000 accuracy 1.0000\n"));
}

TEST(ClassificationReportTest, OneRunHasNoSeedLines) {
  const std::string table =
      FormatTable(Combine({Score(kCategories, kTruth, kPredicted)}), "one", {7});
  EXPECT_THAT(table, HasSubstr("overall accuracy 0.5000\n"));
  EXPECT_THAT(table, ::testing::Not(HasSubstr("seed")));
}

}  // namespace
}  // namespace motionq::tools
