#include "tools/search_tuning.h"

#include <algorithm>
#include <map>

#include "gtest/gtest.h"

namespace motionq::tools {
namespace {

TEST(StratifiedFoldsTest, DealsEveryCategoryEvenlyOverTheFolds) {
  const std::vector<int> truth = {0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2, 2, 2};
  const std::vector<int> fold = StratifiedFolds(truth, 3, 7);
  ASSERT_EQ(fold.size(), truth.size());
  std::map<int, std::vector<int>> per_category;  // category -> clips per fold
  for (size_t i = 0; i < truth.size(); ++i) {
    ASSERT_GE(fold[i], 0);
    ASSERT_LT(fold[i], 3);
    per_category[truth[i]].resize(3);
    ++per_category[truth[i]][fold[i]];
  }
  for (const auto& [category, counts] : per_category) {
    EXPECT_LE(*std::max_element(counts.begin(), counts.end()) -
                  *std::min_element(counts.begin(), counts.end()),
              1)
        << "category " << category;
  }
  EXPECT_EQ(StratifiedFolds(truth, 3, 7), fold);
}

// Three pairs of clips, one of each category per pair. Category 0 holds a level throughout,
// category 1 alternates one above and one below its pair's level: a pair shares its profile (the
// means over slices of 4 windows), so the one nearest clip by profile is always the other
// category's, while DTW puts every clip beside its own category.
std::vector<search::IndexedClipInfo> MisleadingProfiles(std::vector<int>* truth) {
  std::vector<search::IndexedClipInfo> clips;
  for (int pair = 0; pair < 3; ++pair) {
    for (int category = 0; category < 2; ++category) {
      search::IndexedClipInfo clip;
      clip.clip_id = static_cast<std::int64_t>(clips.size());
      const float level = 1 + 0.25f * static_cast<float>(pair);
      for (int j = 0; j < 32; ++j) {
        const float value = category == 0 ? level : level + (j % 2 == 0 ? 1.0f : -1.0f);
        clip.features.push_back(FeaturePoint{value, value, value});
      }
      clips.push_back(std::move(clip));
      truth->push_back(category);
    }
  }
  return clips;
}

TEST(TuneSearchTest, ScoresEverySettingAndChoosesByCrossValidation) {
  std::vector<int> truth;
  const std::vector<search::IndexedClipInfo> clips = MisleadingProfiles(&truth);
  TuningOptions options;
  options.bands = {0.1, 0.3};
  options.candidate_counts = {1, 5};
  options.folds = 2;
  options.threads = 1;
  auto result = TuneSearch(clips, truth, {"low", "high"}, search::SearchOptions(), options);
  ASSERT_TRUE(result.ok()) << result.status();

  ASSERT_EQ(result->curve.size(), 6u);  // 2 bands x (exact, top-1, top-5)
  for (const SettingScore& score : result->curve) {
    const double expected = score.setting.candidates == 1 ? 0.0 : 1.0;
    EXPECT_EQ(score.report.accuracy, expected)
        << "band " << score.setting.band << ", candidates " << score.setting.candidates;
  }
  EXPECT_EQ(result->curve[0].setting.candidates, 0);
  EXPECT_EQ(result->curve[2].setting.candidates, 1);

  ASSERT_EQ(result->exact.chosen.size(), 2u);
  for (const SearchSetting& setting : result->exact.chosen) {
    EXPECT_EQ(setting.candidates, 0);
    EXPECT_EQ(setting.band, 0.3);  // every band ties; the wider one is kept
  }
  EXPECT_EQ(result->exact.held_out.accuracy, 1.0);
  ASSERT_EQ(result->approximate.chosen.size(), 2u);
  for (const SearchSetting& setting : result->approximate.chosen) {
    EXPECT_EQ(setting.candidates, 5);
  }
  EXPECT_EQ(result->approximate.held_out.accuracy, 1.0);
}

TEST(TuneSearchTest, RejectsNoBandsAndImpossibleFolds) {
  std::vector<int> truth;
  const std::vector<search::IndexedClipInfo> clips = MisleadingProfiles(&truth);
  TuningOptions options;
  options.threads = 1;
  EXPECT_EQ(TuneSearch(clips, truth, {"low", "high"}, {}, options).status().code(),
            absl::StatusCode::kInvalidArgument);
  options.bands = {0.2};
  options.folds = 7;
  auto too_many = TuneSearch(clips, truth, {"low", "high"}, {}, options);
  EXPECT_EQ(too_many.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(too_many.status().message().find("2 to 6 folds, got 7"), std::string::npos)
      << too_many.status();
}

}  // namespace
}  // namespace motionq::tools
