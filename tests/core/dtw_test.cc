#include "core/dtw.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace motionq {
namespace {

FeatureMatrix RandomSequence(std::mt19937_64& rng, int rows) {
  std::normal_distribution<double> normal(0, 1);
  FeatureMatrix m(rows, 3);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

// Textbook full-matrix DTW, the reference.
double ReferenceDtw(const FeatureMatrix& a, const FeatureMatrix& b) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(b.rows());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(n + 1, std::vector<double>(m + 1, inf));
  d[0][0] = 0;
  for (int i = 1; i <= n; ++i) {
    for (int j = 1; j <= m; ++j) {
      const double cost = (a.row(i - 1) - b.row(j - 1)).norm();
      d[i][j] = cost + std::min({d[i - 1][j], d[i][j - 1], d[i - 1][j - 1]});
    }
  }
  return d[n][m] / (n + m);
}

TEST(DtwTest, EqualsTheFullMatrixReference) {
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 30; ++trial) {
    const FeatureMatrix a = RandomSequence(rng, 1 + rng() % 40);
    const FeatureMatrix b = RandomSequence(rng, 1 + rng() % 40);
    EXPECT_NEAR(DtwDistance(a, b), ReferenceDtw(a, b), 1e-12);
  }
}

TEST(DtwTest, IdenticalAndTimeWarpedSequencesAreClose) {
  std::mt19937_64 rng(2);
  const FeatureMatrix a = RandomSequence(rng, 30);
  EXPECT_EQ(DtwDistance(a, a), 0.0);
  FeatureMatrix stretched(60, 3);  // each window twice: the same motion, half as fast
  for (int i = 0; i < 60; ++i) stretched.row(i) = a.row(i / 2);
  EXPECT_EQ(DtwDistance(a, stretched), 0.0);
  EXPECT_EQ(DtwDistance(a, stretched, {.band_fraction = 0.1}), 0.0);
}

TEST(DtwTest, BandOnlyRaisesTheCostAndFullBandChangesNothing) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const FeatureMatrix a = RandomSequence(rng, 5 + rng() % 50);
    const FeatureMatrix b = RandomSequence(rng, 5 + rng() % 50);
    const double full = DtwDistance(a, b);
    EXPECT_EQ(DtwDistance(a, b, {.band_fraction = 1.0}), full);
    const double banded = DtwDistance(a, b, {.band_fraction = 0.1});
    EXPECT_TRUE(std::isfinite(banded));  // a path always exists
    EXPECT_GE(banded, full - 1e-12);
  }
}

// The band's definition: row i of n at normalised time t = i / (n - 1) may use the columns within
// band_fraction of t, never fewer than the diagonal's, each row reaching where the next starts.
TEST(DtwTest, BandWindowsFollowTheirDefinition) {
  BandWindows windows;
  for (int n = 1; n <= 40; ++n) {
    for (int m = 1; m <= 40; ++m) {
      for (const double band : {0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.99}) {
        DtwBand(n, m, band, windows);
        for (int i = 0; i < n; ++i) {
          const double t = n == 1 ? 0.0 : double(i) / (n - 1);
          const int diagonal = static_cast<int>(std::lround(t * (m - 1)));
          const int lo = std::clamp(static_cast<int>(std::ceil((t - band) * (m - 1))), 0, diagonal);
          int hi = std::clamp(static_cast<int>(std::floor((t + band) * (m - 1))), diagonal, m - 1);
          if (i + 1 < n) {
            const double next = double(i + 1) / (n - 1);
            const int next_diagonal = static_cast<int>(std::lround(next * (m - 1)));
            hi = std::max(hi, std::clamp(static_cast<int>(std::ceil((next - band) * (m - 1))), 0,
                                         next_diagonal) -
                                  1);
          } else {
            hi = m - 1;
          }
          ASSERT_EQ(windows.lo[i], lo) << n << " x " << m << " band " << band << " row " << i;
          ASSERT_EQ(windows.hi[i], hi) << n << " x " << m << " band " << band << " row " << i;
        }
      }
    }
  }
}

TEST(DtwTest, EarlyAbandonReturnsInfinityOnlyAboveTheThreshold) {
  std::mt19937_64 rng(6);
  const FeatureMatrix a = RandomSequence(rng, 40);
  const FeatureMatrix b = RandomSequence(rng, 35);
  const double d = DtwDistance(a, b);
  EXPECT_EQ(DtwDistance(a, b, {.abandon_above = 2 * d}), d);
  EXPECT_TRUE(std::isinf(DtwDistance(a, b, {.abandon_above = 0.5 * d})));
  EXPECT_TRUE(std::isinf(DtwDistance(a, FeatureMatrix(0, 3))));
}

TEST(DtwTest, SymbolCostCountsDifferingBodyParts) {
  const std::vector<Symbol> a = {Symbol::kNull, Symbol::kNull};
  const std::vector<Symbol> b = {Symbol::kTAL, Symbol::kTAL};
  EXPECT_DOUBLE_EQ(DtwDistance(std::span<const Symbol>(a), std::span<const Symbol>(b)),
                   3.0 * 2 / 4);
  const std::vector<Symbol> c = {Symbol::kT, Symbol::kTA, Symbol::kTA, Symbol::kL};
  const std::vector<Symbol> d = {Symbol::kT, Symbol::kTA, Symbol::kL};
  EXPECT_EQ(DtwDistance(std::span<const Symbol>(c), std::span<const Symbol>(d)), 0.0);
  const std::vector<Symbol> e = {Symbol::kA};
  const std::vector<Symbol> f = {Symbol::kTA};
  EXPECT_DOUBLE_EQ(DtwDistance(std::span<const Symbol>(e), std::span<const Symbol>(f)), 0.5);
}

}  // namespace
}  // namespace motionq
