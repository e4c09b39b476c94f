// The distractor check: a few real clips stored once among many time-warped, noisy copies of
// other clips (tools/motion_corpus.h); a second recording of each stored clip (every other
// frame, rotation noise) is searched for, and must find its original first.
//
// Deterministic for a seed. Thread safety: pure function; each search uses options.threads.
#ifndef MOTIONQ_TOOLS_DISTRACTOR_CHECK_H_
#define MOTIONQ_TOOLS_DISTRACTOR_CHECK_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/codebook.h"
#include "core/motion.h"
#include "core/skeleton.h"
#include "search/query.h"

namespace motionq::tools {

struct RealClip {
  std::string name;
  const Motion* motion = nullptr;      // not owned; must outlive the call
  const Skeleton* skeleton = nullptr;  // not owned
  FeatureMatrix features;              // raw window features of `motion`
};

struct DistractorOptions {
  int database_size = 1000;  // originals included
  int frame_step = 2;        // 120 fps recordings re-recorded at 60
  double noise_degrees = 0.5;
  search::SearchOptions search;  // k is set to 1
  std::uint64_t seed = 1;
};

struct DistractorOutcome {
  int found = 0;  // re-recordings whose first hit is their original
  int queries = 0;
  std::vector<double> milliseconds;  // per search
};

// Fails when `others` is empty, an original lacks its motion or skeleton, a re-recording's
// features cannot be extracted, or a search fails.
absl::StatusOr<DistractorOutcome> RunDistractorCheck(const std::vector<RealClip>& originals,
                                                     const std::vector<FeatureMatrix>& others,
                                                     const Codebook& codebook,
                                                     const DistractorOptions& options);

}  // namespace motionq::tools

#endif  // MOTIONQ_TOOLS_DISTRACTOR_CHECK_H_
