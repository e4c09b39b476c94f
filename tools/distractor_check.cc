#include "tools/distractor_check.h"

#include <chrono>
#include <random>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/window_features.h"
#include "search/clip_index.h"
#include "search/indexed_clip.h"
#include "tools/motion_corpus.h"
#include "util/status.h"

namespace motionq::tools {

absl::StatusOr<DistractorOutcome> RunDistractorCheck(const std::vector<RealClip>& originals,
                                                     const std::vector<FeatureMatrix>& others,
                                                     const Codebook& codebook,
                                                     const DistractorOptions& options) {
  if (others.empty()) {
    return absl::InvalidArgumentError("the distractor check needs clips to copy as distractors");
  }
  std::mt19937_64 random(options.seed);
  std::vector<search::IndexedClipInfo> queries;
  std::vector<search::IndexedClipInfo> stored;
  for (const RealClip& original : originals) {
    if (original.motion == nullptr || original.skeleton == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("distractor check: ", original.name, " has no motion or skeleton"));
    }
    const Motion recording = AlteredRecording(*original.motion, *original.skeleton,
                                              options.frame_step, options.noise_degrees, random);
    MOTIONQ_ASSIGN_OR_RETURN(FeatureMatrix features,
                             ExtractFeatures(recording, *original.skeleton, codebook.features()));
    queries.push_back(search::IndexUnderCodebook(codebook, features));
    search::IndexedClipInfo clip = search::IndexUnderCodebook(codebook, original.features);
    clip.clip_id = static_cast<std::int64_t>(stored.size()) + 1;
    clip.name = original.name;
    stored.push_back(std::move(clip));
  }
  MotionCorpus corpus(others, options.seed);
  while (static_cast<int>(stored.size()) < options.database_size) {
    CorpusClip made = corpus.Next();
    search::IndexedClipInfo clip = search::IndexUnderCodebook(codebook, made.features);
    clip.clip_id = static_cast<std::int64_t>(stored.size()) + 1;
    clip.name = std::move(made.name);
    stored.push_back(std::move(clip));
  }
  search::ClipIndex index;
  index.Reset(1, std::move(stored));
  search::SearchOptions search = options.search;
  search.k = 1;
  DistractorOutcome outcome;
  for (size_t i = 0; i < queries.size(); ++i) {
    const search::IndexedClipInfo& query = queries[i];
    const auto start = std::chrono::steady_clock::now();
    MOTIONQ_ASSIGN_OR_RETURN(
        std::vector<search::SearchHit> hits,
        index.Search({query.histogram, query.features, query.symbols}, search));
    outcome.milliseconds.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    ++outcome.queries;
    outcome.found +=
        !hits.empty() && hits.front().clip->clip_id == static_cast<std::int64_t>(i) + 1;
  }
  return outcome;
}

}  // namespace motionq::tools
