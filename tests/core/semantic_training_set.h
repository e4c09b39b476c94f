// A codebook training set that covers the semantic cube: clips for each of the 8 combinations
// of still (low amplitude) and moving (high amplitude) torso, arms and legs.
#ifndef MOTIONQ_TESTS_CORE_SEMANTIC_TRAINING_SET_H_
#define MOTIONQ_TESTS_CORE_SEMANTIC_TRAINING_SET_H_

#include <vector>

#include "core/codebook.h"
#include "core/window_features.h"
#include "tests/core/synthetic_motion.h"

namespace motionq::testing {

inline constexpr double kStillAmplitude = 0.5;
inline constexpr double kMovingAmplitude = 20;

inline std::vector<FeatureMatrix> CubeTrainingClips(const Skeleton& skeleton,
                                                    const FeatureConfig& config) {
  std::vector<FeatureMatrix> clips;
  for (int corner = 0; corner < 8; ++corner) {
    for (int take = 0; take < 2; ++take) {
      const std::array<double, 3> amplitude = {corner & 1 ? kMovingAmplitude : kStillAmplitude,
                                               corner & 2 ? kMovingAmplitude : kStillAmplitude,
                                               corner & 4 ? kMovingAmplitude : kStillAmplitude};
      const Motion motion =
          OscillatingMotion(skeleton, 8, 120, amplitude, 100 + 10 * corner + take);
      clips.push_back(*ExtractFeatures(motion, skeleton, config));
    }
  }
  return clips;
}

inline Codebook CubeCodebook(const Skeleton& skeleton, std::uint64_t seed = 1) {
  TrainingOptions options;
  options.seed = seed;
  absl::StatusOr<Codebook> codebook =
      Codebook::Train(CubeTrainingClips(skeleton, options.features), options);
  EXPECT_TRUE(codebook.ok()) << codebook.status();
  return *codebook;
}

}  // namespace motionq::testing

#endif  // MOTIONQ_TESTS_CORE_SEMANTIC_TRAINING_SET_H_
