#include "core/quantization.h"

#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "core/histogram_distance.h"
#include "tests/core/semantic_training_set.h"

namespace motionq {
namespace {

TEST(RunLengthTest, EncodesAndDecodes) {
  const std::vector<Symbol> symbols = {Symbol::kL, Symbol::kL, Symbol::kTL,  Symbol::kL,
                                       Symbol::kL, Symbol::kL, Symbol::kNull};
  const std::vector<SymbolRun> runs = RunLengthEncode(symbols);
  EXPECT_EQ(runs, (std::vector<SymbolRun>{
                      {Symbol::kL, 2}, {Symbol::kTL, 1}, {Symbol::kL, 3}, {Symbol::kNull, 1}}));
  EXPECT_EQ(RunLengthDecode(runs), symbols);
  EXPECT_TRUE(RunLengthEncode(std::vector<Symbol>{}).empty());
}

TEST(HistogramTest, SumsToOneAndCountsFractions) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Symbol> symbols(1 + rng() % 500);
    for (Symbol& s : symbols) s = static_cast<Symbol>(rng() % kSymbolCount);
    const Histogram h = HistogramOf(std::span<const Symbol>(symbols));
    EXPECT_NEAR(std::accumulate(h.begin(), h.end(), 0.0), 1.0, 1e-12);
    const std::vector<SymbolRun> runs = RunLengthEncode(symbols);
    EXPECT_EQ(HistogramOf(std::span<const SymbolRun>(runs)), h);
    EXPECT_DOUBLE_EQ(h[static_cast<int>(symbols[0])] * symbols.size(),
                     std::count(symbols.begin(), symbols.end(), symbols[0]));
  }
  const Histogram empty = HistogramOf(std::span<const Symbol>());
  EXPECT_EQ(std::accumulate(empty.begin(), empty.end(), 0.0), 0.0);
}

TEST(QuantizeMotionTest, SixtyAndOneTwentyFpsGiveNearlyTheSameHistogram) {
  const Skeleton skeleton = testing::CmuSkeleton();
  const Codebook codebook = testing::CubeCodebook(skeleton);
  // A motion that changes over time: arms ramp up while the legs calm down.
  for (std::uint64_t seed : {1, 2, 3}) {
    Motion fast, slow;
    for (auto [motion, fps] : {std::pair{&fast, 120.0}, std::pair{&slow, 60.0}}) {
      *motion = testing::OscillatingMotion(skeleton, 12, fps, {0, 0, 0}, seed);
      const Motion arms = testing::OscillatingMotion(skeleton, 12, fps, {0, 25, 0}, seed + 10);
      const Motion legs = testing::OscillatingMotion(skeleton, 12, fps, {0, 0, 25}, seed + 20);
      const int frames = motion->frame_count();
      for (int t = 0; t < frames; ++t) {
        const double ramp = static_cast<double>(t) / frames;
        for (int c = 0; c < 62; ++c) {
          const size_t i = static_cast<size_t>(t) * 62 + c;
          motion->values[i] += ramp * arms.values[i] + (1 - ramp) * legs.values[i];
        }
      }
    }
    const QuantizedClip a = *QuantizeMotion(codebook, fast, skeleton);
    const QuantizedClip b = *QuantizeMotion(codebook, slow, skeleton);
    EXPECT_LT(HistogramDistance(a.histogram, b.histogram, HistogramMetric::kL1), 0.1)
        << "seed " << seed;
  }
}

TEST(QuantizeMotionTest, ClipShorterThanAWindowGetsOneSymbol) {
  const Skeleton skeleton = testing::CmuSkeleton();
  const Codebook codebook = testing::CubeCodebook(skeleton);
  const Motion motion = testing::OscillatingMotion(skeleton, 0.2, 120, {0, 0, 20}, 4);
  const QuantizedClip clip = *QuantizeMotion(codebook, motion, skeleton);
  ASSERT_EQ(clip.symbols.size(), 1u);
  EXPECT_EQ(clip.runs.size(), 1u);
  EXPECT_DOUBLE_EQ(clip.histogram[static_cast<int>(clip.symbols[0])], 1.0);
}

}  // namespace
}  // namespace motionq
