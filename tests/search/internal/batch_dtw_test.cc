#include "search/internal/batch_dtw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tests/search/random_sequences.h"

namespace motionq::search::internal {
namespace {

// A batch of random candidates against a random query, each with its DtwDistance and a
// threshold at, below or above it.
template <typename Point>
struct RandomBatch {
  std::vector<Point> query;
  std::vector<std::vector<Point>> points;
  std::vector<BandWindows> windows;
  std::vector<BatchCandidate<Point>> candidates;
  std::vector<double> expected;

  template <typename Make>
  RandomBatch(std::mt19937_64& random, const Make& make) {
    const int n = RandomLength(random);
    query = make(random, n);
    const double band = 0.05 * (random() % 21);
    const int count = 1 + random() % kBatchLanes;
    points.resize(count);
    windows.resize(count);
    candidates.resize(count);
    expected.resize(count);
    const int base = RandomLength(random);
    for (int c = 0; c < count; ++c) {
      // Mostly lengths near each other, as batches are; some far off.
      const int m =
          random() % 4 == 0 ? RandomLength(random) : std::max(1, base + int(random() % 9) - 4);
      points[c] = make(random, m);
      DtwBand(n, m, band, windows[c]);
      expected[c] = DtwDistance(std::span<const Point>(query), std::span<const Point>(points[c]),
                                DtwOptions{.band_fraction = band});
      const double scale = std::array{0.5, 0.999999, 1.000001, 2.0}[random() % 4];
      candidates[c] = {points[c], &windows[c], expected[c] * scale * (n + m)};
    }
  }
  // Whether candidate c's distance exceeds `factor` times its threshold.
  bool Above(int c, double factor = 1.0) const {
    const double cells = double(query.size()) + double(points[c].size());
    return expected[c] * cells > factor * candidates[c].abandon_above && expected[c] > 0;
  }
};

// Every lane returns DtwDistance's bits, or +infinity exactly when the distance exceeds its
// threshold, whatever the other lanes hold.
template <typename Point, typename Make>
void ExpectBatchesEqualDtw(std::mt19937_64& random, const Make& make,
                           InstructionSet instruction_set) {
  for (int trial = 0; trial < 150; ++trial) {
    const RandomBatch<Point> batch(random, make);
    std::vector<double> got(batch.candidates.size());
    BatchDtw(std::span<const Point>(batch.query),
             std::span<const BatchCandidate<Point>>(batch.candidates), got.data(), instruction_set);
    for (int c = 0; c < static_cast<int>(got.size()); ++c) {
      if (batch.Above(c)) {
        EXPECT_TRUE(std::isinf(got[c])) << "trial " << trial << " lane " << c;
      } else {
        EXPECT_EQ(got[c], batch.expected[c]) << "trial " << trial << " lane " << c;
      }
    }
  }
}

// The screen keeps every candidate within its threshold and drops those far above it.
template <typename Point, typename Make>
void ExpectScreenKeepsEveryCandidateWithin(std::mt19937_64& random, const Make& make,
                                           InstructionSet instruction_set) {
  int dropped = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const RandomBatch<Point> batch(random, make);
    bool kept[kBatchLanes];
    ScreenBatch(std::span<const Point>(batch.query),
                std::span<const BatchCandidate<Point>>(batch.candidates), kept, instruction_set);
    for (int c = 0; c < static_cast<int>(batch.candidates.size()); ++c) {
      if (!batch.Above(c)) {
        EXPECT_TRUE(kept[c]) << "trial " << trial << " lane " << c;
      }
      if (batch.Above(c, 1.999)) {
        EXPECT_FALSE(kept[c]) << "trial " << trial << " lane " << c;
        ++dropped;
      }
    }
  }
  EXPECT_GT(dropped, 0);
}

// Every test runs on each instruction set this CPU supports.
class BatchDtwTest : public testing::TestWithParam<InstructionSet> {};

TEST_P(BatchDtwTest, FeatureLanesEqualDtwDistance) {
  std::mt19937_64 random(31);
  ExpectBatchesEqualDtw<FeaturePoint>(random, RandomWalk, GetParam());
}

TEST_P(BatchDtwTest, SymbolLanesEqualDtwDistance) {
  std::mt19937_64 random(32);
  ExpectBatchesEqualDtw<Symbol>(random, RandomRuns, GetParam());
}

TEST_P(BatchDtwTest, FeatureScreenKeepsEveryCandidateWithinItsThreshold) {
  std::mt19937_64 random(33);
  ExpectScreenKeepsEveryCandidateWithin<FeaturePoint>(random, RandomWalk, GetParam());
}

TEST_P(BatchDtwTest, SymbolScreenKeepsEveryCandidateWithinItsThreshold) {
  std::mt19937_64 random(34);
  ExpectScreenKeepsEveryCandidateWithin<Symbol>(random, RandomRuns, GetParam());
}

INSTANTIATE_TEST_SUITE_P(SupportedInstructionSets, BatchDtwTest,
                         testing::ValuesIn(SupportedInstructionSets()),
                         [](const testing::TestParamInfo<InstructionSet>& info) {
                           return std::string(InstructionSetName(info.param));
                         });

}  // namespace
}  // namespace motionq::search::internal
