#include "search/internal/batch_dtw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tests/search/random_sequences.h"

namespace motionq::search::internal {
namespace {

// Every lane returns DtwDistance's bits, or +infinity exactly when the distance exceeds its
// threshold, whatever the other lanes hold.
template <typename Point, typename Make>
void ExpectBatchesEqualDtw(std::mt19937_64& random, const Make& make,
                           InstructionSet instruction_set) {
  for (int trial = 0; trial < 150; ++trial) {
    const int n = RandomLength(random);
    const std::vector<Point> query = make(random, n);
    const double band = 0.05 * (random() % 21);
    const int count = 1 + random() % kBatchLanes;
    std::vector<std::vector<Point>> points(count);
    std::vector<BandWindows> windows(count);
    std::vector<BatchCandidate<Point>> batch(count);
    std::vector<double> expected(count);
    const int base = RandomLength(random);
    for (int c = 0; c < count; ++c) {
      // Mostly lengths near each other, as batches are; some far off.
      const int m =
          random() % 4 == 0 ? RandomLength(random) : std::max(1, base + int(random() % 9) - 4);
      points[c] = make(random, m);
      DtwBand(n, m, band, windows[c]);
      expected[c] = DtwDistance(std::span<const Point>(query), std::span<const Point>(points[c]),
                                DtwOptions{.band_fraction = band});
      // Thresholds at, below and above the distance.
      const double scale = std::array{0.5, 0.999999, 1.000001, 2.0}[random() % 4];
      batch[c] = {points[c], &windows[c], expected[c] * scale * (n + m)};
    }
    std::vector<double> got(count);
    BatchDtw(std::span<const Point>(query), std::span<const BatchCandidate<Point>>(batch),
             got.data(), instruction_set);
    for (int c = 0; c < count; ++c) {
      const double cells = double(n) + double(points[c].size());
      if (expected[c] * cells > batch[c].abandon_above && expected[c] > 0) {
        EXPECT_TRUE(std::isinf(got[c])) << "trial " << trial << " lane " << c;
      } else {
        EXPECT_EQ(got[c], expected[c]) << "trial " << trial << " lane " << c;
      }
    }
  }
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

INSTANTIATE_TEST_SUITE_P(SupportedInstructionSets, BatchDtwTest,
                         testing::ValuesIn(SupportedInstructionSets()),
                         [](const testing::TestParamInfo<InstructionSet>& info) {
                           return std::string(InstructionSetName(info.param));
                         });

}  // namespace
}  // namespace motionq::search::internal
