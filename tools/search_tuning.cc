#include "tools/search_tuning.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "absl/strings/str_cat.h"
#include "tools/eval_methods.h"
#include "util/status.h"

namespace motionq::tools {
namespace {

search::SearchOptions WithSetting(search::SearchOptions options, const SearchSetting& setting) {
  options.band_fraction = setting.band;
  options.candidates = setting.candidates;
  return options;
}

// Accuracy of leave-one-out 1-NN among `pool` alone.
absl::StatusOr<double> PoolAccuracy(const std::vector<search::IndexedClipInfo>& clips,
                                    const std::vector<int>& truth, const std::vector<int>& pool,
                                    const search::SearchOptions& options, int threads) {
  std::vector<search::IndexedClipInfo> members;
  for (int i : pool) members.push_back(clips[i]);
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<int> predicted,
                           NearestCategories(std::move(members), truth, options, threads));
  int right = 0;
  for (size_t p = 0; p < pool.size(); ++p) right += predicted[p] == truth[pool[p]];
  return pool.empty() ? 0.0 : static_cast<double>(right) / static_cast<double>(pool.size());
}

// `settings` index into `predictions` (leave-one-out over every clip, per setting).
absl::StatusOr<NestedChoice> ChooseNested(const std::vector<search::IndexedClipInfo>& clips,
                                          const std::vector<int>& truth,
                                          const std::vector<std::string>& categories,
                                          const std::vector<int>& fold, int folds,
                                          const std::vector<SearchSetting>& settings,
                                          const std::vector<std::vector<int>>& predictions,
                                          const search::SearchOptions& base, int threads) {
  NestedChoice choice;
  std::vector<int> held_out_predicted(truth.size(), -1);
  for (int f = 0; f < folds; ++f) {
    std::vector<int> pool;
    for (size_t i = 0; i < truth.size(); ++i) {
      if (fold[i] != f) pool.push_back(static_cast<int>(i));
    }
    // Ties go to the setting listed last: lists run from narrow bands and few candidates to
    // wide and many, and with equal evidence the less constrained search is the safer choice.
    size_t best = 0;
    double best_accuracy = -1;
    for (size_t s = 0; s < settings.size(); ++s) {
      MOTIONQ_ASSIGN_OR_RETURN(
          double accuracy,
          PoolAccuracy(clips, truth, pool, WithSetting(base, settings[s]), threads));
      if (accuracy >= best_accuracy) {
        best_accuracy = accuracy;
        best = s;
      }
    }
    choice.chosen.push_back(settings[best]);
    for (size_t i = 0; i < truth.size(); ++i) {
      if (fold[i] == f) held_out_predicted[i] = predictions[best][i];
    }
  }
  choice.held_out = Score(categories, truth, held_out_predicted);
  return choice;
}

}  // namespace

std::vector<int> StratifiedFolds(const std::vector<int>& truth, int folds, std::uint64_t seed) {
  std::vector<int> order(truth.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return truth[a] < truth[b]; });
  std::vector<int> fold(truth.size());
  for (size_t r = 0; r < order.size(); ++r) fold[order[r]] = static_cast<int>(r % folds);
  return fold;
}

absl::StatusOr<TuningResult> TuneSearch(const std::vector<search::IndexedClipInfo>& clips,
                                        const std::vector<int>& truth,
                                        const std::vector<std::string>& categories,
                                        const search::SearchOptions& base,
                                        const TuningOptions& options) {
  if (options.bands.empty()) return absl::InvalidArgumentError("tuning needs at least one band");
  if (options.folds < 2 || static_cast<size_t>(options.folds) > clips.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("tuning needs 2 to ", clips.size(), " folds, got ", options.folds));
  }
  std::vector<SearchSetting> exact, approximate, all;
  for (double band : options.bands) exact.push_back({band, 0});
  for (int candidates : options.candidate_counts) {
    for (double band : options.bands) approximate.push_back({band, candidates});
  }
  all = exact;
  all.insert(all.end(), approximate.begin(), approximate.end());

  TuningResult result;
  std::vector<std::vector<int>> predictions;
  for (const SearchSetting& setting : all) {
    MOTIONQ_ASSIGN_OR_RETURN(
        std::vector<int> predicted,
        NearestCategories(clips, truth, WithSetting(base, setting), options.threads));
    result.curve.push_back({setting, Score(categories, truth, predicted)});
    predictions.push_back(std::move(predicted));
  }

  const std::vector<int> fold = StratifiedFolds(truth, options.folds, options.seed);
  const std::vector<std::vector<int>> exact_predictions(predictions.begin(),
                                                        predictions.begin() + exact.size());
  MOTIONQ_ASSIGN_OR_RETURN(result.exact,
                           ChooseNested(clips, truth, categories, fold, options.folds, exact,
                                        exact_predictions, base, options.threads));
  if (!approximate.empty()) {
    const std::vector<std::vector<int>> approximate_predictions(predictions.begin() + exact.size(),
                                                                predictions.end());
    MOTIONQ_ASSIGN_OR_RETURN(
        result.approximate, ChooseNested(clips, truth, categories, fold, options.folds, approximate,
                                         approximate_predictions, base, options.threads));
  }
  return result;
}

}  // namespace motionq::tools
