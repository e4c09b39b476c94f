// Leave-one-out 1-NN classification with the semantic codebook (sGMMEM) and the paper's
// baselines: k-means (8) over the raw frames (Fig. 7), k-means over the 3-dim window features
// (Fig. 7) and LVQ over the 3-dim window features (Fig. 8).
//
// Every model is fitted on the training clips (which may be the evaluated clips themselves, as
// in the paper); each evaluated clip is then classified by its nearest other evaluated clip.
#ifndef MOTIONQ_TOOLS_EVAL_METHODS_H_
#define MOTIONQ_TOOLS_EVAL_METHODS_H_

#include <cstdint>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/codebook.h"
#include "search/indexed_clip.h"
#include "search/query.h"
#include "tools/clip_set.h"

namespace motionq::tools {

enum class Method { kSgmmem, kKMeans62, kKMeans3, kLvq };

// "sgmmem", "kmeans62", "kmeans3", "lvq".
absl::StatusOr<Method> ParseMethod(std::string_view name);
std::string_view MethodName(Method method);

struct EvalSettings {
  Method method = Method::kSgmmem;
  TrainingOptions training;      // sGMMEM; its seed is replaced per run
  search::SearchOptions search;  // baselines use only the metric
  int threads = 2;
};

// predicted[i] = truth of the nearest other clip of `eval`. `train_truth` (category per
// training clip, -1 if unknown) is only needed by LVQ. Fails if LVQ lacks training labels or
// the codebook cannot be trained.
absl::StatusOr<std::vector<int>> LeaveOneOutPredictions(const std::vector<LoadedClip>& eval,
                                                        const std::vector<int>& truth,
                                                        const std::vector<LoadedClip>& train,
                                                        const std::vector<int>& train_truth,
                                                        const EvalSettings& settings,
                                                        std::uint64_t seed);

// Fits the sGMMEM codebook on `train` (seed replaced by `seed`) and indexes `eval` under it:
// clip i of `eval` gets id i.
absl::StatusOr<std::vector<search::IndexedClipInfo>> IndexWithCodebook(
    const std::vector<LoadedClip>& eval, const std::vector<LoadedClip>& train,
    const EvalSettings& settings, std::uint64_t seed);

// predicted[i] = truth[id] of the nearest clip to clips[i] among the others under `options`
// (k and exclude are set per query; ids index `truth`), -1 when none passes the filter.
absl::StatusOr<std::vector<int>> NearestCategories(std::vector<search::IndexedClipInfo> clips,
                                                   const std::vector<int>& truth,
                                                   const search::SearchOptions& options,
                                                   int threads);

}  // namespace motionq::tools

#endif  // MOTIONQ_TOOLS_EVAL_METHODS_H_
