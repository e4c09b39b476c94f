#include "core/codebook.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "core/quantization.h"
#include "tests/core/semantic_training_set.h"

namespace motionq {
namespace {

using ::testing::HasSubstr;

class CodebookTest : public ::testing::Test {
 protected:
  Skeleton skeleton_ = testing::CmuSkeleton();
  FeatureConfig config_;
};

// Fraction of windows quantized to `symbol` for a motion with the given part amplitudes.
double Share(const Codebook& codebook, const Skeleton& skeleton, std::array<double, 3> amplitude,
             Symbol symbol, std::uint64_t seed = 999) {
  const Motion motion = testing::OscillatingMotion(skeleton, 6, 120, amplitude, seed);
  absl::StatusOr<QuantizedClip> clip = QuantizeMotion(codebook, motion, skeleton);
  EXPECT_TRUE(clip.ok()) << clip.status();
  return clip->histogram[static_cast<int>(symbol)];
}

TEST_F(CodebookTest, LabelsFollowTheBodyPartsThatMove) {
  const Codebook codebook = testing::CubeCodebook(skeleton_);
  const double lo = testing::kStillAmplitude, hi = testing::kMovingAmplitude;
  EXPECT_GT(Share(codebook, skeleton_, {lo, lo, hi}, Symbol::kL), 0.9);   // only the legs
  EXPECT_GT(Share(codebook, skeleton_, {0, 0, 0}, Symbol::kNull), 0.99);  // nothing moves
  EXPECT_GT(Share(codebook, skeleton_, {hi, lo, hi}, Symbol::kTL), 0.9);  // torso and legs
  EXPECT_GT(Share(codebook, skeleton_, {lo, hi, lo}, Symbol::kA), 0.9);
  EXPECT_GT(Share(codebook, skeleton_, {hi, hi, hi}, Symbol::kTAL), 0.9);
}

TEST_F(CodebookTest, EmLogLikelihoodNeverDecreases) {
  for (std::uint64_t seed : {1, 2, 3}) {
    TrainingOptions options;
    options.seed = seed;
    options.corner_start = false;  // follow a k-means++ start
    options.restarts = 1;
    absl::StatusOr<Codebook> codebook =
        Codebook::Train(testing::CubeTrainingClips(skeleton_, config_), options);
    ASSERT_TRUE(codebook.ok());
    const std::vector<double>& trace = codebook->summary().log_likelihood_trace;
    ASSERT_GE(trace.size(), 2u);
    for (size_t i = 1; i < trace.size(); ++i) {
      EXPECT_GE(trace[i], trace[i - 1] - 1e-9 * std::abs(trace[i - 1])) << "iteration " << i;
    }
    EXPECT_DOUBLE_EQ(trace.back(), codebook->summary().log_likelihood);
  }
}

TEST_F(CodebookTest, SameSeedGivesTheSameCodebookAndSymbols) {
  const std::vector<FeatureMatrix> clips = testing::CubeTrainingClips(skeleton_, config_);
  TrainingOptions options;
  options.seed = 42;
  options.corner_start = false;
  const Codebook a = *Codebook::Train(clips, options);
  const Codebook b = *Codebook::Train(clips, options);
  EXPECT_EQ(a.ToProto().SerializeAsString(), b.ToProto().SerializeAsString());
  for (const FeatureMatrix& clip : clips) EXPECT_EQ(a.Quantize(clip), b.Quantize(clip));
}

TEST_F(CodebookTest, DifferentSeedsAgreeOnTheModel) {
  const std::vector<FeatureMatrix> clips = testing::CubeTrainingClips(skeleton_, config_);
  TrainingOptions options;
  options.seed = 1;
  const Codebook reference = *Codebook::Train(clips, options);
  for (std::uint64_t seed = 2; seed <= 5; ++seed) {
    options.seed = seed;
    const Codebook other = *Codebook::Train(clips, options);
    EXPECT_LT((other.means() - reference.means()).cwiseAbs().maxCoeff(), 1e-3) << seed;
    for (const FeatureMatrix& clip : clips)
      EXPECT_EQ(other.Quantize(clip), reference.Quantize(clip));
  }
}

TEST_F(CodebookTest, ResponsibilitiesAreAPosteriorAndQuantizeIsTheirArgmax) {
  const Codebook codebook = testing::CubeCodebook(skeleton_);
  const FeatureMatrix features = *ExtractFeatures(
      testing::OscillatingMotion(skeleton_, 5, 120, {3, 10, 1}, 3), skeleton_, config_);
  const Codebook::Responsibilities r = codebook.ResponsibilitiesOf(features);
  const std::vector<Symbol> symbols = codebook.Quantize(features);
  for (Eigen::Index i = 0; i < r.rows(); ++i) {
    EXPECT_NEAR(r.row(i).sum(), 1.0, 1e-12);
    Eigen::Index best;
    r.row(i).maxCoeff(&best);
    EXPECT_EQ(static_cast<int>(symbols[i]), best);
  }
  double weight_sum = 0;
  for (double w : codebook.weights()) weight_sum += w;
  EXPECT_NEAR(weight_sum, 1.0, 1e-9);
}

TEST_F(CodebookTest, RejectsUnusableTrainingSets) {
  TrainingOptions options;
  EXPECT_THAT(Codebook::Train({}, options).status().message(), HasSubstr("at least 8 windows"));
  FeatureMatrix negative = FeatureMatrix::Ones(20, 3);
  negative(3, 1) = -1;
  EXPECT_EQ(Codebook::Train({negative}, options).status().code(),
            absl::StatusCode::kInvalidArgument);
  options.restarts = 0;
  options.corner_start = false;
  EXPECT_FALSE(Codebook::Train({FeatureMatrix::Ones(20, 3)}, options).ok());
}

TEST_F(CodebookTest, ProtoRoundTripKeepsTheModel) {
  const Codebook codebook = testing::CubeCodebook(skeleton_);
  const v1::Codebook proto = codebook.ToProto();
  absl::StatusOr<Codebook> back = Codebook::FromProto(proto);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->means(), codebook.means());
  EXPECT_EQ(back->weights(), codebook.weights());
  EXPECT_EQ(back->variance(), codebook.variance());
  EXPECT_EQ(back->features(), codebook.features());
  EXPECT_EQ(back->summary().window_count, codebook.summary().window_count);
  EXPECT_EQ(back->ToProto().SerializeAsString(), proto.SerializeAsString());
}

}  // namespace
}  // namespace motionq
