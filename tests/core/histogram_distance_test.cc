#include "core/histogram_distance.h"

#include <gtest/gtest.h>

namespace motionq {
namespace {

constexpr Histogram kA = {0.5, 0.5, 0, 0, 0, 0, 0, 0};
constexpr Histogram kB = {0, 0.5, 0.5, 0, 0, 0, 0, 0};

TEST(HistogramDistanceTest, KnownValues) {
  EXPECT_DOUBLE_EQ(HistogramDistance(kA, kB, HistogramMetric::kL1), 1.0);
  EXPECT_DOUBLE_EQ(HistogramDistance(kA, kB, HistogramMetric::kL2), std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(HistogramDistance(kA, kB, HistogramMetric::kChiSquare), 1.0);
  EXPECT_DOUBLE_EQ(HistogramDistance(kA, kB, HistogramMetric::kIntersection), 0.5);
}

TEST(HistogramDistanceTest, ZeroForIdenticalAndSymmetric) {
  for (HistogramMetric m : {HistogramMetric::kL1, HistogramMetric::kL2, HistogramMetric::kChiSquare,
                            HistogramMetric::kIntersection}) {
    EXPECT_DOUBLE_EQ(HistogramDistance(kA, kA, m), 0.0) << HistogramMetricName(m);
    EXPECT_DOUBLE_EQ(HistogramDistance(kA, kB, m), HistogramDistance(kB, kA, m));
    EXPECT_EQ(*ParseHistogramMetric(HistogramMetricName(m)), m);
  }
  EXPECT_FALSE(ParseHistogramMetric("cosine").ok());
}

}  // namespace
}  // namespace motionq
