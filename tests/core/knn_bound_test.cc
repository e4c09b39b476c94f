#include "core/internal/knn_bound.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <random>

namespace motionq::internal {
namespace {

using Bins = float[kSymbolCount];

// B and Z (chi-square's, over the bins where the query is 0) as core/internal/knn_bound.h defines
// them, against the limits for `threshold`.
bool Prunes(const Bins& row, const Bins& query, HistogramMetric metric, const PruneLimit& limit,
            float threshold) {
  int all = 0, zero_bins = 0;
  for (int b = 0; b < kSymbolCount; ++b) {
    const int distance = std::abs(BinCode(row[b]) - limit.query_codes()[b]);
    const int term = std::min(std::max(distance, 1), PruneLimit::kBinCap);
    all += term;
    if (metric == HistogramMetric::kChiSquare && query[b] == 0) zero_bins += term;
  }
  const PruneLimit::Limits limits = limit.For(threshold);
  return all >= limits.all || zero_bins >= limits.zero_bins;
}

// The distance the scan compares with its threshold: squared for L2.
double ScanDistance(const Bins& row, const Bins& query, HistogramMetric metric) {
  Histogram x, q;
  for (int b = 0; b < kSymbolCount; ++b) {
    x[b] = row[b];
    q[b] = query[b];
  }
  const double d = HistogramDistance(x, q, metric);
  return metric == HistogramMetric::kL2 ? d * d : d;
}

// Bins on and beside code boundaries (c / 255 and the floats next to it), zeros, bins of 1 and
// above, in rows that need not sum to 1.
float AwkwardBin(std::mt19937_64& rng, float near) {
  switch (rng() % 6) {
    case 0:
      return 0;
    case 1:
      return static_cast<float>(rng() % 3) + static_cast<float>(rng() % 1000) / 1000;  // >= 1 too
    default: {
      const int code =
          std::clamp(static_cast<int>(near * 255) + static_cast<int>(rng() % 7) - 3, 0, 255);
      const float edge = static_cast<float>(code / 255.0);
      const float toward[] = {0.0f, 2.0f};
      return std::max(0.0f, rng() % 3 == 0 ? edge : std::nextafter(edge, toward[rng() % 2]));
    }
  }
}

TEST(KnnBoundTest, BinCodesAreTheFloorOf255TimesTheBinCappedAt255) {
  EXPECT_EQ(BinCode(0), 0);
  EXPECT_EQ(BinCode(static_cast<float>(1 / 255.0)), 1);
  EXPECT_EQ(BinCode(std::nextafter(static_cast<float>(1 / 255.0), 0.0f)), 0);
  EXPECT_EQ(BinCode(0.5f), 127);
  EXPECT_EQ(BinCode(std::nextafter(1.0f, 0.0f)), 254);
  EXPECT_EQ(BinCode(1), 255);
  EXPECT_EQ(BinCode(40), 255);
  EXPECT_EQ(BinCode(std::numeric_limits<float>::quiet_NaN()), 255);
  EXPECT_EQ(BinCode(-0.5f), 255);
}

TEST(KnnBoundTest, NeverPrunesARowBelowTheThreshold) {
  std::mt19937_64 rng(41);
  for (int trial = 0; trial < 20000; ++trial) {
    Bins query, row;
    for (int b = 0; b < kSymbolCount; ++b) {
      query[b] = AwkwardBin(rng, static_cast<float>(rng() % 256) / 255);
      row[b] = AwkwardBin(rng, query[b]);
    }
    const double largest_row_sum = std::accumulate(row, row + kSymbolCount, 0.0) * (1 + rng() % 2);
    for (HistogramMetric metric : {HistogramMetric::kL1, HistogramMetric::kL2,
                                   HistogramMetric::kChiSquare, HistogramMetric::kIntersection}) {
      const PruneLimit limit(metric, query, largest_row_sum);
      const double distance = ScanDistance(row, query, metric);
      // A threshold just above the row's distance, which the row must not be pruned at.
      const float above = std::nextafter(static_cast<float>(distance * (1 + 1e-6) + 1e-7), 1e9f);
      ASSERT_FALSE(Prunes(row, query, metric, limit, above))
          << HistogramMetricName(metric) << " trial " << trial << " distance " << distance;
    }
  }
}

TEST(KnnBoundTest, PrunesFarRowsAndNothingForAnUnusableQueryOrThreshold) {
  const Bins query = {1, 0, 0, 0, 0, 0, 0, 0};
  const Bins far = {0, 1, 0, 0, 0, 0, 0, 0};
  for (HistogramMetric metric : {HistogramMetric::kL1, HistogramMetric::kL2,
                                 HistogramMetric::kChiSquare, HistogramMetric::kIntersection}) {
    const PruneLimit limit(metric, query, 1.0);
    EXPECT_TRUE(Prunes(far, query, metric, limit, 0.001f)) << HistogramMetricName(metric);
    EXPECT_FALSE(Prunes(far, query, metric, limit, std::numeric_limits<float>::infinity()));
  }
  Bins unusable = {0.5f, 0.5f, 0, 0, 0, 0, 0, 0};
  unusable[3] = -0.25f;
  EXPECT_FALSE(Prunes(far, unusable, HistogramMetric::kL1,
                      PruneLimit(HistogramMetric::kL1, unusable, 1.0), 0.0f));
  unusable[3] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(Prunes(far, unusable, HistogramMetric::kChiSquare,
                      PruneLimit(HistogramMetric::kChiSquare, unusable, 1.0), 0.0f));
}

}  // namespace
}  // namespace motionq::internal
