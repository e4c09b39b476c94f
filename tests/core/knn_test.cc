#include "core/knn.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <string>

namespace motionq {
namespace {

Histogram RandomHistogram(std::mt19937_64& rng) {
  Histogram h;
  double total = 0;
  for (double& bin : h) {
    // Some empty bins, as real clips have.
    bin = rng() % 3 == 0 ? 0.0 : std::uniform_real_distribution<double>(0, 1)(rng);
    total += bin;
  }
  if (total == 0) h[0] = total = 1;
  for (double& bin : h) bin /= total;
  return h;
}

// Sorts every stored histogram by (distance, id), computed in double from the stored floats.
std::vector<Neighbor> BruteForce(const std::vector<std::pair<std::int64_t, Histogram>>& items,
                                 const Histogram& query, int k, HistogramMetric metric) {
  std::vector<Neighbor> all;
  for (const auto& [id, h] : items) {
    Histogram stored;
    for (int b = 0; b < kSymbolCount; ++b) stored[b] = static_cast<float>(h[b]);
    Histogram q;
    for (int b = 0; b < kSymbolCount; ++b) q[b] = static_cast<float>(query[b]);
    all.push_back({id, HistogramDistance(stored, q, metric)});
  }
  std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
  });
  all.resize(std::min<size_t>(all.size(), k));
  return all;
}

// Every test runs on each scan kernel this CPU supports.
class KnnTest : public testing::TestWithParam<InstructionSet> {};

TEST_P(KnnTest, ManyEqualHistogramsAreRankedBySmallerIdWhateverTheOrderOfStorage) {
  std::mt19937_64 rng(23);
  const Histogram shapes[3] = {RandomHistogram(rng), RandomHistogram(rng), RandomHistogram(rng)};
  HistogramIndex index(GetParam());
  std::vector<std::pair<std::int64_t, Histogram>> items;
  std::vector<std::int64_t> ids(3000);
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i) * 7 + 1;
  std::shuffle(ids.begin(), ids.end(), rng);  // rows no longer follow id order
  for (std::size_t i = 0; i < ids.size(); ++i) {
    items.push_back({ids[i], shapes[i % 3]});
    ASSERT_TRUE(index.Add(ids[i], items.back().second).ok());
  }
  const auto expect_brute_force_order = [&] {
    for (HistogramMetric metric : {HistogramMetric::kL1, HistogramMetric::kL2,
                                   HistogramMetric::kChiSquare, HistogramMetric::kIntersection}) {
      for (const Histogram& query : shapes) {
        const std::vector<Neighbor> got = index.Search(query, 25, metric);
        const std::vector<Neighbor> want = BruteForce(items, query, 25, metric);
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t i = 0; i < got.size(); ++i) {
          EXPECT_EQ(got[i].id, want[i].id) << HistogramMetricName(metric) << " rank " << i;
        }
      }
    }
  };
  expect_brute_force_order();
  // Removed rows must stop counting, before and after the index compacts them.
  std::sort(items.begin(), items.end());
  for (int i = 0; i < 1000; ++i) ASSERT_TRUE(index.Remove(items[2 * i].first).ok());
  std::vector<std::pair<std::int64_t, Histogram>> kept;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i % 2 == 1 || i >= 2000) kept.push_back(items[i]);
  }
  items = kept;
  expect_brute_force_order();
}

TEST_P(KnnTest, EqualsBruteForceForEveryMetric) {
  std::mt19937_64 rng(17);
  HistogramIndex index(GetParam());
  std::vector<std::pair<std::int64_t, Histogram>> items;
  for (int i = 0; i < 2000; ++i) {
    const std::int64_t id = static_cast<std::int64_t>(rng() % 1000000);
    if (index.Contains(id)) continue;
    items.push_back({id, RandomHistogram(rng)});
    ASSERT_TRUE(index.Add(id, items.back().second).ok());
  }
  for (HistogramMetric metric : {HistogramMetric::kL1, HistogramMetric::kL2,
                                 HistogramMetric::kChiSquare, HistogramMetric::kIntersection}) {
    for (int q = 0; q < 20; ++q) {
      const Histogram query = RandomHistogram(rng);
      const std::vector<Neighbor> got = index.Search(query, 10, metric);
      const std::vector<Neighbor> want = BruteForce(items, query, 10, metric);
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].id, want[i].id) << HistogramMetricName(metric) << " rank " << i;
        EXPECT_NEAR(got[i].distance, want[i].distance, 1e-5);
      }
    }
  }
}

TEST_P(KnnTest, TiesAreBrokenBySmallerId) {
  HistogramIndex index(GetParam());
  const Histogram same = {0.25, 0.25, 0.25, 0.25, 0, 0, 0, 0};
  for (std::int64_t id : {50, 7, 300, 12}) ASSERT_TRUE(index.Add(id, same).ok());
  ASSERT_TRUE(index.Add(1, {1, 0, 0, 0, 0, 0, 0, 0}).ok());
  const std::vector<Neighbor> got = index.Search(same, 3, HistogramMetric::kChiSquare);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].id, 7);
  EXPECT_EQ(got[1].id, 12);
  EXPECT_EQ(got[2].id, 50);
  EXPECT_EQ(got[0].distance, 0.0);
}

TEST_P(KnnTest, ExcludeRemoveAndSmallK) {
  HistogramIndex index(GetParam());
  ASSERT_TRUE(index.Add(1, {1, 0, 0, 0, 0, 0, 0, 0}).ok());
  ASSERT_TRUE(index.Add(2, {0.9, 0.1, 0, 0, 0, 0, 0, 0}).ok());
  ASSERT_TRUE(index.Add(3, {0, 1, 0, 0, 0, 0, 0, 0}).ok());
  EXPECT_EQ(index.Add(2, {}).code(), absl::StatusCode::kAlreadyExists);
  const Histogram query = {1, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(index.Search(query, 1, HistogramMetric::kL1, 1)[0].id, 2);
  EXPECT_TRUE(index.Search(query, 0, HistogramMetric::kL1).empty());
  EXPECT_EQ(index.Search(query, 10, HistogramMetric::kL1).size(), 3u);
  ASSERT_TRUE(index.Remove(1).ok());
  EXPECT_EQ(index.Remove(1).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(index.size(), 2u);
  const std::vector<Neighbor> after = index.Search(query, 10, HistogramMetric::kL1);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0].id, 2);
  EXPECT_EQ(after[1].id, 3);
  EXPECT_NEAR(after[1].distance, 2.0, 1e-6);
}

TEST_P(KnnTest, AdmitRestrictsTheSearchToTheIdsItAccepts) {
  std::mt19937_64 rng(29);
  HistogramIndex index(GetParam());
  std::vector<std::pair<std::int64_t, Histogram>> even;
  for (std::int64_t id = 1; id <= 500; ++id) {
    const Histogram h = RandomHistogram(rng);
    ASSERT_TRUE(index.Add(id, h).ok());
    if (id % 2 == 0) even.push_back({id, h});
  }
  const auto is_even = [](std::int64_t id) { return id % 2 == 0; };
  for (HistogramMetric metric : {HistogramMetric::kL1, HistogramMetric::kChiSquare}) {
    const Histogram query = RandomHistogram(rng);
    const std::vector<Neighbor> got = index.Search(query, 10, metric, std::nullopt, is_even);
    const std::vector<Neighbor> want = BruteForce(even, query, 10, metric);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].id, want[i].id);
  }
  EXPECT_TRUE(index
                  .Search(RandomHistogram(rng), 10, HistogramMetric::kL1, std::nullopt,
                          [](std::int64_t) { return false; })
                  .empty());
}

TEST_P(KnnTest, RemovedIdsCanBeAddedAgainAndNonFiniteBinsAreRejected) {
  HistogramIndex index(GetParam());
  for (std::int64_t id = 1; id <= 40; ++id) {
    ASSERT_TRUE(index.Add(id, {1, 0, 0, 0, 0, 0, 0, 0}).ok());
  }
  for (std::int64_t id = 1; id <= 40; id += 2) ASSERT_TRUE(index.Remove(id).ok());  // compacts
  ASSERT_TRUE(index.Remove(40).ok());
  EXPECT_FALSE(index.Contains(40));
  ASSERT_TRUE(index.Add(40, {0, 1, 0, 0, 0, 0, 0, 0}).ok());
  ASSERT_TRUE(index.Add(3, {0, 1, 0, 0, 0, 0, 0, 0}).ok());  // before every stored id but 2
  EXPECT_EQ(index.size(), 21u);
  const std::vector<Neighbor> got = index.Search({0, 1, 0, 0, 0, 0, 0, 0}, 3, HistogramMetric::kL1);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], (Neighbor{3, 0.0}));
  EXPECT_EQ(got[1], (Neighbor{40, 0.0}));
  EXPECT_EQ(got[2], (Neighbor{2, 2.0}));

  Histogram bad = {0.5, 0.5, 0, 0, 0, 0, 0, 0};
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  const absl::Status status = index.Add(99, bad);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("bin 1"), std::string::npos) << status;
  EXPECT_FALSE(index.Contains(99));
  EXPECT_EQ(index.size(), 21u);
}

// Near the query, on and beside the codes' boundaries (c / 255), some bins of 1 and above, sums
// other than 1: where the scan's lower bound is tightest.
Histogram NearAndAwkward(std::mt19937_64& rng, const Histogram& query) {
  Histogram h;
  const double scale[] = {1.0, 1.0, 0.5, 3.0};
  const double s = scale[rng() % 4];
  for (int b = 0; b < kSymbolCount; ++b) {
    const int code =
        std::clamp(static_cast<int>(query[b] * s * 255) + static_cast<int>(rng() % 5) - 2, 0, 300);
    const float edge = static_cast<float>(code / 255.0);
    h[b] = rng() % 2 ? edge : std::nextafter(edge, rng() % 2 ? 0.0f : 2.0f);
  }
  return h;
}

// Searching for all rows puts off every pruning (the threshold stays infinite until the last
// row), so its first k must be exactly what the pruned search for k returns.
TEST_P(KnnTest, PruningChangesNoResult) {
  std::mt19937_64 rng(37);
  HistogramIndex index(GetParam());
  std::vector<Histogram> queries;
  for (int q = 0; q < 6; ++q) queries.push_back(RandomHistogram(rng));
  queries.push_back({0, 0, 0, 0, 0, 0, 0, 0});
  queries.push_back({1.5, 0, 1.0 / 255, 2.0 / 255, 0, 0, 0, 0.25});
  std::int64_t id = 0;
  for (const Histogram& query : queries) {
    for (int i = 0; i < 400; ++i) ASSERT_TRUE(index.Add(++id, NearAndAwkward(rng, query)).ok());
    for (int i = 0; i < 100; ++i) ASSERT_TRUE(index.Add(++id, RandomHistogram(rng)).ok());
  }
  ASSERT_TRUE(index.Add(++id, {40, 0, 0, 0, 0, 0, 0, 0}).ok());  // the largest sum, then removed
  const auto expect_unchanged = [&] {
    for (HistogramMetric metric : {HistogramMetric::kL1, HistogramMetric::kL2,
                                   HistogramMetric::kChiSquare, HistogramMetric::kIntersection}) {
      for (const Histogram& query : queries) {
        for (int k : {1, 10, 100}) {
          std::vector<Neighbor> want = index.Search(query, static_cast<int>(index.size()), metric);
          want.resize(k);
          EXPECT_EQ(index.Search(query, k, metric), want)
              << HistogramMetricName(metric) << " k " << k;
        }
      }
    }
  };
  expect_unchanged();
  for (std::int64_t removed = 1; removed < id; removed += 3)
    ASSERT_TRUE(index.Remove(removed).ok());
  ASSERT_TRUE(index.Remove(id).ok());
  expect_unchanged();  // after compaction, with a new largest sum
}

TEST(KnnKernelsTest, EveryKernelReturnsTheSameBits) {
  std::mt19937_64 rng(31);
  std::vector<HistogramIndex> indexes;
  for (InstructionSet kernel : SupportedInstructionSets()) indexes.emplace_back(kernel);
  ASSERT_FALSE(indexes.empty());
  // 1,003 rows: the last block is partly padding, for every width.
  for (std::int64_t id = 1; id <= 1003; ++id) {
    const Histogram h = RandomHistogram(rng);
    for (HistogramIndex& index : indexes) ASSERT_TRUE(index.Add(id, h).ok());
  }
  for (std::int64_t id = 5; id <= 1003; id += 9) {
    for (HistogramIndex& index : indexes) ASSERT_TRUE(index.Remove(id).ok());
  }
  for (HistogramMetric metric : {HistogramMetric::kL1, HistogramMetric::kL2,
                                 HistogramMetric::kChiSquare, HistogramMetric::kIntersection}) {
    for (int q = 0; q < 10; ++q) {
      const Histogram query = RandomHistogram(rng);
      const std::vector<Neighbor> want = indexes[0].Search(query, 50, metric);
      ASSERT_EQ(want.size(), 50u);
      for (const HistogramIndex& index : indexes) {
        EXPECT_EQ(index.Search(query, 50, metric), want) << HistogramMetricName(metric);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SupportedInstructionSets, KnnTest,
                         testing::ValuesIn(SupportedInstructionSets()),
                         [](const testing::TestParamInfo<InstructionSet>& info) {
                           return std::string(InstructionSetName(info.param));
                         });

}  // namespace
}  // namespace motionq
