#include "core/window_features.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <limits>
#include <random>

#include "core/internal/largest_eigenvalue.h"
#include "tests/core/synthetic_motion.h"

namespace motionq {
namespace {

using ::testing::HasSubstr;

Motion RandomMotion(int channels, int frames, double fps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  Motion motion;
  motion.fps = fps;
  motion.channel_count = channels;
  motion.values.resize(static_cast<size_t>(channels) * frames);
  // Per-channel offsets and scales make the raw (uncentred) case non-trivial.
  std::vector<double> offset(channels), scale(channels);
  for (int c = 0; c < channels; ++c) {
    offset[c] = 30 * normal(rng);
    scale[c] = std::exp(normal(rng));
  }
  for (int t = 0; t < frames; ++t) {
    for (int c = 0; c < channels; ++c) {
      motion.values[static_cast<size_t>(t) * channels + c] = offset[c] + scale[c] * normal(rng);
    }
  }
  return motion;
}

// sigma1 / sqrt(rows) of the window sub-matrix by a full SVD, the reference.
double ReferenceFeature(const Motion& motion, const std::vector<int>& columns, int first, int rows,
                        bool centered) {
  Eigen::MatrixXd window(rows, static_cast<Eigen::Index>(columns.size()));
  for (int t = 0; t < rows; ++t) {
    for (size_t j = 0; j < columns.size(); ++j) {
      window(t, static_cast<Eigen::Index>(j)) =
          motion.values[static_cast<size_t>(first + t) * motion.channel_count + columns[j]];
    }
  }
  if (centered) window.rowwise() -= window.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(window);
  return svd.singularValues()(0) / std::sqrt(static_cast<double>(rows));
}

class SigmaTest : public ::testing::TestWithParam<FeatureVariant> {};

// Every window's feature against ReferenceFeature, with 12-frame windows every 5 frames (they
// overlap, and the stride does not divide the window).
void ExpectFeaturesMatchReference(const Motion& motion, const BodyPartChannels& parts,
                                  FeatureVariant variant) {
  FeatureConfig config;
  config.window_seconds = 0.1;   // 12 frames
  config.stride_seconds = 0.04;  // 5 frames
  config.variant = variant;
  absl::StatusOr<FeatureMatrix> features = ExtractFeatures(motion, parts, config);
  ASSERT_TRUE(features.ok()) << features.status();
  ASSERT_EQ(features->rows(), 1 + (motion.frame_count() - 12) / 5);
  for (Eigen::Index k = 0; k < features->rows(); ++k) {
    for (int p = 0; p < kBodyPartCount; ++p) {
      const double expected = ReferenceFeature(motion, parts.columns[p], static_cast<int>(k) * 5,
                                               12, variant != FeatureVariant::kRaw);
      EXPECT_NEAR((*features)(k, p), expected, 1e-7 * expected) << "window " << k << " part " << p;
    }
  }
}

TEST_P(SigmaTest, MatchesJacobiSvdOnRandomWindows) {
  const Skeleton skeleton = testing::CmuSkeleton();
  const BodyPartChannels parts = *ResolveBodyParts(skeleton, CmuBodyPartMap());
  ExpectFeaturesMatchReference(RandomMotion(62, 257, 120, 7), parts, GetParam());
}

INSTANTIATE_TEST_SUITE_P(RawAndCentered, SigmaTest,
                         ::testing::Values(FeatureVariant::kRaw, FeatureVariant::kCentered));

// Parts are padded with zero columns to a multiple of 4 inside ExtractFeatures; widths that
// leave 3 padding columns (1, 5, 9) must give the same singular values as the plain window.
TEST_P(SigmaTest, MatchesJacobiSvdForPartWidthsThatNeedPadding) {
  BodyPartChannels parts;
  parts.columns = {std::vector<int>{0}, std::vector<int>{1, 2, 3, 4, 5},
                   std::vector<int>{6, 7, 8, 9, 10, 11, 12, 13, 14}};
  parts.channel_count = 15;
  ExpectFeaturesMatchReference(RandomMotion(15, 203, 120, 11), parts, GetParam());
}

TEST(LargestEigenvalueTest, MatchesSelfAdjointSolverWithWarmStarts) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0, 1);
  internal::LargestEigenvalueSolver solver(24);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::MatrixXd a(40, 24);
    for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
    const Eigen::MatrixXd gram = a.transpose() * a;  // symmetric, both triangles
    const double expected = gram.selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff();
    EXPECT_NEAR(solver.Solve(gram), expected, 1e-7 * expected);
  }
  EXPECT_EQ(solver.Solve(Eigen::MatrixXd::Zero(24, 24)), 0.0);
}

TEST(WindowGeometryTest, ConvertsSecondsWithTheFrameRate) {
  const FeatureConfig config;  // 0.5 s windows, 0.125 s stride
  absl::StatusOr<WindowGeometry> g120 = ComputeWindowGeometry(600, 120, config);
  ASSERT_TRUE(g120.ok());
  EXPECT_EQ(g120->window_frames, 60);
  EXPECT_EQ(g120->stride_frames, 15);
  EXPECT_EQ(g120->window_count, 1 + (600 - 60) / 15);
  absl::StatusOr<WindowGeometry> g60 = ComputeWindowGeometry(300, 60, config);
  ASSERT_TRUE(g60.ok());
  EXPECT_EQ(g60->window_frames, 30);
  EXPECT_EQ(g60->stride_frames, 8);  // 7.5 rounds to 8
}

TEST(WindowGeometryTest, ClipShorterThanOneWindowGivesOneShortWindow) {
  absl::StatusOr<WindowGeometry> g = ComputeWindowGeometry(59, 120, FeatureConfig{});
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->window_count, 1);
  EXPECT_EQ(g->window_frames, 59);
  absl::StatusOr<WindowGeometry> exact = ComputeWindowGeometry(60, 120, FeatureConfig{});
  EXPECT_EQ(exact->window_count, 1);
  EXPECT_EQ(exact->window_frames, 60);
}

TEST(WindowGeometryTest, RejectsBadInput) {
  EXPECT_EQ(ComputeWindowGeometry(0, 120, FeatureConfig{}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(ComputeWindowGeometry(100, 0, FeatureConfig{}).ok());
  EXPECT_FALSE(ComputeWindowGeometry(100, std::nan(""), FeatureConfig{}).ok());
  FeatureConfig bad;
  bad.stride_seconds = -1;
  EXPECT_FALSE(ComputeWindowGeometry(100, 120, bad).ok());
  bad = FeatureConfig{};
  bad.window_seconds = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ValidateFeatureConfig(bad).ok());
}

TEST(WindowFeaturesTest, SixtyAndOneTwentyFpsOfTheSameMotionAgree) {
  const Skeleton skeleton = testing::CmuSkeleton();
  for (FeatureVariant variant : {FeatureVariant::kRaw, FeatureVariant::kCentered,
                                 FeatureVariant::kCenteredVelocityUnwrapped}) {
    FeatureConfig config;
    config.variant = variant;
    const Motion fast = testing::OscillatingMotion(skeleton, 10, 120, {5, 20, 30}, 11);
    const Motion slow = testing::OscillatingMotion(skeleton, 10, 60, {5, 20, 30}, 11);
    absl::StatusOr<FeatureMatrix> a = ExtractFeatures(fast, skeleton, config);
    absl::StatusOr<FeatureMatrix> b = ExtractFeatures(slow, skeleton, config);
    ASSERT_TRUE(a.ok() && b.ok());
    // 60 fps strides are 8 frames (0.133 s) against 15 (0.125 s): compare over time.
    const double mean_a = a->mean(), mean_b = b->mean();
    EXPECT_NEAR(mean_a, mean_b, 0.03 * mean_a) << FeatureVariantName(variant);
    for (int p = 0; p < 3; ++p) {
      EXPECT_NEAR(a->col(p).mean(), b->col(p).mean(), 0.03 * a->col(p).mean());
    }
  }
}

TEST(WindowFeaturesTest, CentringRemovesThePoseAndKeepsTheMovement) {
  const Skeleton skeleton = testing::CmuSkeleton();
  const Motion still = testing::OscillatingMotion(skeleton, 3, 120, {0, 0, 0}, 5);
  FeatureConfig config;
  config.variant = FeatureVariant::kCentered;
  FeatureMatrix centered = *ExtractFeatures(still, skeleton, config);
  EXPECT_LT(centered.maxCoeff(), 1e-6);
  config.variant = FeatureVariant::kRaw;
  FeatureMatrix raw = *ExtractFeatures(still, skeleton, config);
  EXPECT_GT(raw.minCoeff(), 1.0);  // the paper's form sees the pose offsets
}

TEST(WindowFeaturesTest, ConstantRootVelocityIsNotMovementInTheVelocityVariant) {
  const Skeleton skeleton = testing::CmuSkeleton();
  const BodyPartChannels parts = *ResolveBodyParts(skeleton, CmuBodyPartMap());
  Motion walk = testing::OscillatingMotion(skeleton, 3, 120, {0, 0, 0}, 5);
  for (int t = 0; t < walk.frame_count(); ++t) {
    walk.values[static_cast<size_t>(t) * 62 + parts.root_translation_columns[0]] += 0.5 * t;
  }
  FeatureConfig config;
  config.variant = FeatureVariant::kCentered;
  EXPECT_GT(ExtractFeatures(walk, parts, config)->col(0).minCoeff(), 1.0);
  config.variant = FeatureVariant::kCenteredVelocity;
  EXPECT_LT(ExtractFeatures(walk, parts, config)->col(0).maxCoeff(), 1e-6);
}

TEST(WindowFeaturesTest, UnwrappingRemovesFullTurnJumps) {
  const Skeleton skeleton = testing::CmuSkeleton();
  const BodyPartChannels parts = *ResolveBodyParts(skeleton, CmuBodyPartMap());
  const int yaw = parts.rotation_columns[1];  // a root rotation column
  Motion turning = testing::OscillatingMotion(skeleton, 4, 120, {0, 0, 0}, 5);
  Motion wrapped = turning;
  for (int t = 0; t < turning.frame_count(); ++t) {
    const double angle = 150 + 0.5 * t;  // turns through 180 degrees
    turning.values[static_cast<size_t>(t) * 62 + yaw] = angle;
    wrapped.values[static_cast<size_t>(t) * 62 + yaw] = std::remainder(angle, 360.0);
  }
  FeatureConfig config;
  config.variant = FeatureVariant::kCenteredVelocityUnwrapped;
  const FeatureMatrix smooth = *ExtractFeatures(turning, parts, config);
  const FeatureMatrix unwrapped = *ExtractFeatures(wrapped, parts, config);
  EXPECT_LT((smooth - unwrapped).cwiseAbs().maxCoeff(), 1e-6);
  config.variant = FeatureVariant::kCenteredVelocity;
  const FeatureMatrix jumpy = *ExtractFeatures(wrapped, parts, config);
  EXPECT_GT(jumpy.col(0).maxCoeff(), 10 * smooth.col(0).maxCoeff());
}

TEST(WindowFeaturesTest, RejectsMismatchedAndNonFiniteMotions) {
  const Skeleton skeleton = testing::CmuSkeleton();
  Motion motion = testing::OscillatingMotion(skeleton, 1, 120, {1, 1, 1}, 5);
  motion.values[100] = std::nan("");
  absl::StatusOr<FeatureMatrix> nan = ExtractFeatures(motion, skeleton, FeatureConfig{});
  EXPECT_EQ(nan.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(nan.status().message(), HasSubstr("not finite"));
  Motion narrow;
  narrow.channel_count = 10;
  narrow.values.assign(100, 0.0);
  EXPECT_THAT(ExtractFeatures(narrow, skeleton, FeatureConfig{}).status().message(),
              HasSubstr("channels"));
  Motion empty;
  empty.channel_count = 62;
  EXPECT_FALSE(ExtractFeatures(empty, skeleton, FeatureConfig{}).ok());
}

TEST(FeatureVariantTest, NamesRoundTrip) {
  for (FeatureVariant v :
       {FeatureVariant::kRaw, FeatureVariant::kCentered, FeatureVariant::kCenteredVelocity,
        FeatureVariant::kCenteredVelocityUnwrapped}) {
    EXPECT_EQ(*ParseFeatureVariant(FeatureVariantName(v)), v);
  }
  EXPECT_FALSE(ParseFeatureVariant("svd").ok());
}

}  // namespace
}  // namespace motionq
