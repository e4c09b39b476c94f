// Synthetic motion databases shaped like real ones, for benchmarks and tests: every clip is
// made from the window features of real clips (e.g. the CMU clips), so that clip lengths and
// the local structure of the features follow real data, not uniform toy sizes.
//
// A clip is a whole source clip (40%), a random sub-range of one (35%; 30-100% of its length)
// or a concatenation of 2-3 sub-ranges of different sources (25%), then time-warped by a random
// factor in [0.8, 1.25] (with a slow +-5% local variation) and given multiplicative noise
// (log-normal, sigma 0.05) on every feature. Warping resamples the feature rows by linear
// interpolation: a window's features change slowly, so this is close to warping the frames.
//
// Altered recordings (AlteredRecording) work on frames instead: a motion re-sampled to another
// frame rate with Gaussian noise on every rotation channel, as a second recording of the same
// movement would be; their features are extracted as an upload's would be.
//
// Deterministic for a seed. Not thread-safe.
#ifndef MOTIONQ_TOOLS_MOTION_CORPUS_H_
#define MOTIONQ_TOOLS_MOTION_CORPUS_H_

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/motion.h"
#include "core/skeleton.h"
#include "core/symbol.h"
#include "core/window_features.h"

namespace motionq::tools {

struct CorpusClip {
  std::string name;
  int source = 0;  // index of the (first) source clip
  FeatureMatrix features;
};

class MotionCorpus {
 public:
  // `sources`: raw window features of real clips, at least one, none empty.
  MotionCorpus(std::vector<FeatureMatrix> sources, std::uint64_t seed);

  CorpusClip Next();
  // A time-warped, noisy copy of `features` (the alterations of Next, on one given piece).
  FeatureMatrix Alter(const FeatureMatrix& features);

  std::size_t source_count() const { return sources_.size(); }

 private:
  FeatureMatrix SubRange(const FeatureMatrix& features, double min_fraction, double max_fraction);

  std::vector<FeatureMatrix> sources_;
  std::mt19937_64 random_;
  std::int64_t made_ = 0;
};

// The raw window features of every ASF/AMC clip in `folder` (tools/clip_list.h's
// ListAmcFolder: a clip whose subject has no skeleton there reads `fallback_skeleton`), the
// sources of a MotionCorpus. Fails on the first unreadable clip, naming it.
absl::StatusOr<std::vector<FeatureMatrix>> LoadSourceFeatures(const std::string& folder,
                                                              const std::string& fallback_skeleton,
                                                              const FeatureConfig& features);

// Every `step`-th frame of `motion` (fps divided by step), with N(0, noise_degrees) added to
// every rotation channel of `skeleton`'s layout.
Motion AlteredRecording(const Motion& motion, const Skeleton& skeleton, int step,
                        double noise_degrees, std::mt19937_64& random);

}  // namespace motionq::tools

#endif  // MOTIONQ_TOOLS_MOTION_CORPUS_H_
