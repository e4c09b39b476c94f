// Cross-validated choice of the DTW band and of the approximate mode's candidate count.
//
// Every setting is scored by leave-one-out 1-NN over all clips (the curve). The choice is
// nested: clips are dealt into folds stratified by category; for each fold the setting with the
// best leave-one-out accuracy among the other folds' clips alone (neighbours drawn from them
// only) is chosen, and the fold's clips are then classified under it by their nearest other
// clip. The held-out report scores those predictions, each clip once, so no clip's label takes
// part in choosing the setting it is scored under.
//
// Thread safety: the functions are pure; they use up to `threads` threads.
#ifndef MOTIONQ_TOOLS_SEARCH_TUNING_H_
#define MOTIONQ_TOOLS_SEARCH_TUNING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "search/indexed_clip.h"
#include "search/query.h"
#include "tools/classification_report.h"

namespace motionq::tools {

struct SearchSetting {
  double band = search::kDefaultBand;
  int candidates = 0;  // 0: exact
};

struct SettingScore {
  SearchSetting setting;
  ClassificationReport report;  // leave-one-out over every clip
};

// The nested choice for one family of settings (exact, or approximate).
struct NestedChoice {
  std::vector<SearchSetting> chosen;  // per fold
  ClassificationReport held_out;
};

struct TuningOptions {
  std::vector<double> bands;
  std::vector<int> candidate_counts;  // approximate settings; exact is always included
  int folds = 5;
  std::uint64_t seed = 1;  // deals the folds
  int threads = 2;
};

struct TuningResult {
  std::vector<SettingScore> curve;  // bands x (exact, then each candidate count)
  NestedChoice exact;
  NestedChoice approximate;  // empty when no candidate count is given
};

// fold[i] in [0, folds): clips of each category dealt in turn after a seeded shuffle.
std::vector<int> StratifiedFolds(const std::vector<int>& truth, int folds, std::uint64_t seed);

// `clips[i]` has id i and category truth[i] (an index into `categories`); `base` gives the
// metric and re-ranking. Fails on an empty band list, fewer than 2 folds, more folds than
// clips, or a failing search.
absl::StatusOr<TuningResult> TuneSearch(const std::vector<search::IndexedClipInfo>& clips,
                                        const std::vector<int>& truth,
                                        const std::vector<std::string>& categories,
                                        const search::SearchOptions& base,
                                        const TuningOptions& options);

}  // namespace motionq::tools

#endif  // MOTIONQ_TOOLS_SEARCH_TUNING_H_
