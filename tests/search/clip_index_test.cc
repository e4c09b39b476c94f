#include "search/clip_index.h"

#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <thread>
#include <vector>

#include "core/histogram_distance.h"

namespace motionq::search {
namespace {

Histogram RandomHistogram(std::mt19937& random) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Histogram histogram;
  double sum = 0;
  for (double& bin : histogram) sum += (bin = uniform(random));
  for (double& bin : histogram) bin /= sum;
  return histogram;
}

IndexedClipInfo Clip(std::int64_t id, const Histogram& histogram, std::string label = "") {
  IndexedClipInfo clip;
  clip.clip_id = id;
  clip.name = "clip-" + std::to_string(id);
  clip.label = std::move(label);
  clip.histogram = histogram;
  return clip;
}

// The reference: every clip's distance, sorted by (distance, id).
std::vector<std::int64_t> BruteForce(const std::vector<IndexedClipInfo>& clips,
                                     const Histogram& query, int k, const IndexFilter& filter) {
  std::vector<std::pair<double, std::int64_t>> scored;
  Histogram rounded;
  for (int i = 0; i < kSymbolCount; ++i) rounded[i] = static_cast<float>(query[i]);
  for (const IndexedClipInfo& clip : clips) {
    if (!filter.Matches(clip)) continue;
    Histogram stored;
    for (int i = 0; i < kSymbolCount; ++i) stored[i] = static_cast<float>(clip.histogram[i]);
    scored.emplace_back(HistogramDistance(rounded, stored, HistogramMetric::kL1), clip.clip_id);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::int64_t> ids;
  for (int i = 0; i < k && i < static_cast<int>(scored.size()); ++i)
    ids.push_back(scored[i].second);
  return ids;
}

// A histogram-only search (the DTW rankings have their own tests).
std::vector<SearchHit> SearchHistograms(const ClipIndex& index, const Histogram& query, int k,
                                        HistogramMetric metric, IndexFilter filter = {},
                                        std::optional<std::int64_t> exclude = std::nullopt) {
  SearchOptions options;
  options.k = k;
  options.metric = metric;
  options.rerank = Rerank::kNone;
  options.filter = std::move(filter);
  options.exclude = exclude;
  auto hits = index.Search({.histogram = query}, options);
  EXPECT_TRUE(hits.ok()) << hits.status();
  return hits.ok() ? *std::move(hits) : std::vector<SearchHit>();
}

TEST(ClipIndexTest, HistogramSearchMatchesBruteForceThroughUpsertsAndRemovals) {
  std::mt19937 random(42);
  std::vector<IndexedClipInfo> clips;
  for (int id = 1; id <= 200; ++id) {
    clips.push_back(Clip(id, RandomHistogram(random), id % 3 == 0 ? "walk" : "run"));
  }
  ClipIndex index;
  index.Reset(1, clips);
  EXPECT_EQ(index.size(), 200u);
  EXPECT_EQ(index.codebook_version(), 1);

  // Remove every fifth clip, replace the histogram of every seventh.
  std::vector<IndexedClipInfo> expected;
  for (IndexedClipInfo& clip : clips) {
    if (clip.clip_id % 5 == 0) {
      EXPECT_TRUE(index.Remove(clip.clip_id));
      continue;
    }
    if (clip.clip_id % 7 == 0) {
      clip.histogram = RandomHistogram(random);
      index.Upsert(clip);
    }
    expected.push_back(clip);
  }
  EXPECT_FALSE(index.Remove(5));
  EXPECT_EQ(index.size(), expected.size());

  for (int trial = 0; trial < 20; ++trial) {
    const Histogram query = RandomHistogram(random);
    IndexFilter filter;
    if (trial % 2) filter.label = "walk";
    std::vector<std::int64_t> got;
    for (const SearchHit& hit : SearchHistograms(index, query, 7, HistogramMetric::kL1, filter)) {
      got.push_back(hit.clip->clip_id);
    }
    EXPECT_EQ(got, BruteForce(expected, query, 7, filter));
  }
}

TEST(ClipIndexTest, OwnHistogramIsAtDistanceZeroAndCanBeExcluded) {
  std::mt19937 random(1);
  ClipIndex index;
  for (int id = 1; id <= 10; ++id) index.Upsert(Clip(id, RandomHistogram(random)));
  const Histogram own = index.Find(4)->histogram;
  auto hits = SearchHistograms(index, own, 3, HistogramMetric::kChiSquare);
  ASSERT_EQ(hits.size(), 3u);
  EXPECT_EQ(hits[0].clip->clip_id, 4);
  EXPECT_EQ(hits[0].distance, 0.0);
  for (const SearchHit& hit : SearchHistograms(index, own, 3, HistogramMetric::kChiSquare, {}, 4)) {
    EXPECT_NE(hit.clip->clip_id, 4);
  }
  EXPECT_EQ(index.Find(11), nullptr);
}

TEST(ClipIndexTest, SegmentSearchSeesUpsertsAndRemovals) {
  std::mt19937 random(2);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::vector<FeaturePoint> piece(6);
  for (FeaturePoint& point : piece) point = {normal(random), normal(random), normal(random)};
  ClipIndex index;
  for (int id = 1; id <= 3; ++id) {
    IndexedClipInfo clip = Clip(id, RandomHistogram(random));
    clip.features.assign(20, FeaturePoint{5.0f * id, 0, 0});
    // Clip 2 holds the piece at windows 7..12.
    if (id == 2) std::copy(piece.begin(), piece.end(), clip.features.begin() + 7);
    index.Upsert(std::move(clip));
  }
  SegmentSearchOptions options;
  options.k = 1;
  auto found = index.FindSegments({.features = piece}, options);
  ASSERT_TRUE(found.ok()) << found.status();
  ASSERT_EQ(found->size(), 1u);
  EXPECT_EQ((*found)[0].clip->clip_id, 2);
  EXPECT_EQ((*found)[0].first_window, 7);
  EXPECT_EQ((*found)[0].last_window, 12);
  EXPECT_EQ((*found)[0].distance, 0.0);

  ASSERT_TRUE(index.Remove(2));
  found = index.FindSegments({.features = piece}, options);
  ASSERT_TRUE(found.ok()) << found.status();
  ASSERT_EQ(found->size(), 1u);
  EXPECT_NE((*found)[0].clip->clip_id, 2);
  EXPECT_GT((*found)[0].distance, 0.0);

  options.k = 0;
  EXPECT_EQ(index.FindSegments({.features = piece}, options).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ClipIndexTest, TagFilterNeedsEveryTag) {
  ClipIndex index;
  Histogram flat;
  flat.fill(1.0 / kSymbolCount);
  IndexedClipInfo a = Clip(1, flat);
  a.tags = {{"site", "north"}, {"week", "3"}};
  IndexedClipInfo b = Clip(2, flat);
  b.tags = {{"site", "north"}};
  index.Reset(1, {a, b});
  IndexFilter filter;
  filter.tags = {{"site", "north"}, {"week", "3"}};
  auto hits = SearchHistograms(index, flat, 10, HistogramMetric::kL2, filter);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].clip->clip_id, 1);
}

TEST(ClipIndexTest, ConcurrentReadersAndWritersKeepTheIndexConsistent) {
  ClipIndex index;
  std::mt19937 seed_random(3);
  for (int id = 1; id <= 1000; ++id) index.Upsert(Clip(id, RandomHistogram(seed_random)));
  std::atomic<bool> stop{false};
  std::atomic<int> bad{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 4; ++r) {
    readers.emplace_back([&, r] {
      std::mt19937 random(100 + r);
      while (!stop) {
        const auto hits =
            SearchHistograms(index, RandomHistogram(random), 5, HistogramMetric::kChiSquare);
        if (hits.size() != 5) ++bad;
        for (std::size_t i = 1; i < hits.size(); ++i) {
          if (hits[i].distance < hits[i - 1].distance) ++bad;
        }
      }
    });
  }
  std::mt19937 random(7);
  for (int id = 1001; id <= 3000; ++id) {
    index.Upsert(Clip(id, RandomHistogram(random)));
    ASSERT_TRUE(index.Remove(id - 1000));
  }
  stop = true;
  for (std::thread& reader : readers) reader.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_EQ(index.size(), 1000u);
  EXPECT_NE(index.Find(3000), nullptr);
  EXPECT_EQ(index.Find(2000), nullptr);
}

}  // namespace
}  // namespace motionq::search
