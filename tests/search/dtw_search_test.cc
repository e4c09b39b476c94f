// Exact DTW search against brute force: every clip's DtwDistance, sorted by (distance, id).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/dtw.h"
#include "search/clip_index.h"
#include "tests/search/random_sequences.h"

namespace motionq::search {
namespace {

struct Expected {
  std::int64_t id;
  double distance;
};

std::vector<Expected> BruteForce(const std::vector<IndexedClipInfo>& clips,
                                 const SearchQuery& query, const SearchOptions& options) {
  std::vector<Expected> all;
  for (const IndexedClipInfo& clip : clips) {
    if (options.exclude == clip.clip_id || !options.filter.Matches(clip)) continue;
    const DtwOptions dtw{.band_fraction = options.band_fraction};
    const double distance = options.rerank == Rerank::kDtwSymbols
                                ? DtwDistance(query.symbols, std::span(clip.symbols), dtw)
                                : DtwDistance(query.features, std::span(clip.features), dtw);
    all.push_back({clip.clip_id, distance});
  }
  std::sort(all.begin(), all.end(), [](const Expected& a, const Expected& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
  });
  if (static_cast<int>(all.size()) > options.k) all.resize(options.k);
  return all;
}

void ExpectSame(const std::vector<SearchHit>& got, const std::vector<Expected>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].clip->clip_id, want[i].id) << "rank " << i;
    EXPECT_EQ(got[i].distance, want[i].distance) << "rank " << i;  // the same bits
  }
}

// Clips of random lengths; a third are exact copies or time-stretched copies of earlier ones,
// so that distances tie (also at 0) and near neighbours exist, as in real databases.
std::vector<IndexedClipInfo> RandomClips(std::mt19937_64& random, int count) {
  std::vector<IndexedClipInfo> clips;
  for (int id = 1; id <= count; ++id) {
    IndexedClipInfo clip;
    clip.clip_id = id;
    clip.label = id % 3 == 0 ? "walk" : "run";
    if (id > 3 && random() % 3 == 0) {
      const IndexedClipInfo& source = clips[random() % clips.size()];
      const bool stretch = random() % 2 == 0;
      for (std::size_t j = 0; j < source.features.size(); ++j) {
        for (int copies = stretch && j % 3 == 0 ? 2 : 1; copies > 0; --copies) {
          clip.features.push_back(source.features[j]);
          clip.symbols.push_back(source.symbols[j]);
        }
      }
    } else {
      const int length = RandomLength(random);
      clip.features = RandomWalk(random, length);
      clip.symbols = RandomRuns(random, length);
    }
    clip.histogram[static_cast<int>(clip.symbols[0])] = 1;
    clips.push_back(std::move(clip));
  }
  return clips;
}

TEST(DtwSearchTest, ExactSearchEqualsBruteForce) {
  std::mt19937_64 random(21);
  std::vector<IndexedClipInfo> clips = RandomClips(random, 700);
  ClipIndex index;
  index.Reset(1, clips);
  // Removals and replacements on the way, mirrored in `clips`.
  for (int id = 5; id <= 700; id += 11) {
    ASSERT_TRUE(index.Remove(id));
    clips.erase(std::find_if(clips.begin(), clips.end(),
                             [id](const IndexedClipInfo& c) { return c.clip_id == id; }));
  }
  for (IndexedClipInfo& clip : clips) {
    if (clip.clip_id % 13 == 0) {
      clip.features = RandomWalk(random, static_cast<int>(clip.features.size()));
      index.Upsert(clip);
    }
  }
  SearchStats stats;
  int trial = 0;
  for (Rerank rerank : {Rerank::kDtwFeatures, Rerank::kDtwSymbols}) {
    for (double band : {0.05, 0.2, 0.3, 1.0}) {
      for (int k : {1, 10, 100, 1000}) {
        ++trial;
        // Queries: stored clips (excluded or not) and new sequences.
        const IndexedClipInfo& stored = clips[random() % clips.size()];
        const std::vector<FeaturePoint> walk = RandomWalk(random, RandomLength(random));
        const std::vector<Symbol> runs = RandomRuns(random, static_cast<int>(walk.size()));
        const bool use_stored = trial % 2 == 0;
        SearchQuery query;
        query.features = use_stored ? std::span(stored.features) : std::span(walk);
        query.symbols = use_stored ? std::span(stored.symbols) : std::span(runs);
        SearchOptions options;
        options.k = k;
        options.rerank = rerank;
        options.band_fraction = band;
        options.threads = trial % 3;  // 0: one per core
        if (use_stored && trial % 4 == 0) options.exclude = stored.clip_id;
        if (trial % 3 == 0) options.filter.label = "walk";
        auto hits = index.Search(query, options, &stats);
        ASSERT_TRUE(hits.ok()) << hits.status();
        SCOPED_TRACE(testing::Message() << "rerank " << RerankName(rerank) << " band " << band
                                        << " k " << k << " trial " << trial);
        ExpectSame(*hits, BruteForce(clips, query, options));
      }
    }
  }
  // The cascade did its work: some clips dropped at every stage.
  EXPECT_GT(stats.pruned_by_summary, 0);
  EXPECT_GT(stats.dropped_by_screen, 0);
  EXPECT_GT(stats.computed, 0);
  EXPECT_EQ(stats.screened, stats.pruned_by_summary + stats.skipped + stats.dropped_by_screen +
                                stats.abandoned + stats.computed);
}

// Clips that hold one point throughout have that point as every profile slice's mean, so the
// shortlist is the clips whose point is nearest the query's.
TEST(DtwSearchTest, ApproximateSearchRanksTheClipsNearestByProfileByDtw) {
  std::mt19937_64 random(22);
  std::uniform_real_distribution<float> coordinate(-1, 1);
  const auto random_point = [&] {
    return FeaturePoint{coordinate(random), coordinate(random), coordinate(random)};
  };
  std::vector<IndexedClipInfo> clips;
  for (int id = 1; id <= 300; ++id) {
    IndexedClipInfo clip;
    clip.clip_id = id;
    clip.features.assign(RandomLength(random), random_point());
    clip.symbols.assign(clip.features.size(), Symbol::kNull);
    clips.push_back(std::move(clip));
  }
  ClipIndex index;
  index.Reset(1, clips);
  // Removals (the last clip of a block moves into the gap) and replacements, mirrored in `clips`.
  for (int id = 7; id <= 300; id += 13) {
    ASSERT_TRUE(index.Remove(id));
    clips[id - 1].features.clear();
  }
  for (int id = 11; id <= 300; id += 17) {
    if (clips[id - 1].features.empty()) continue;
    clips[id - 1].features.assign(RandomLength(random), random_point());
    clips[id - 1].symbols.assign(clips[id - 1].features.size(), Symbol::kNull);
    index.Upsert(clips[id - 1]);
  }
  std::erase_if(clips, [](const IndexedClipInfo& clip) { return clip.features.empty(); });
  for (int repeat = 0; repeat < 20; ++repeat) {
    const FeaturePoint point = random_point();
    const std::vector<FeaturePoint> features(RandomLength(random), point);
    SearchQuery query;
    query.features = features;
    SearchOptions options;
    options.k = 5;
    options.candidates = 20;
    auto hits = index.Search(query, options);
    ASSERT_TRUE(hits.ok());
    std::vector<IndexedClipInfo> shortlist = clips;
    const auto gap = [&](const IndexedClipInfo& clip) {
      double squared = 0;
      for (int d = 0; d < 3; ++d) squared += std::pow(clip.features[0][d] - point[d], 2);
      return squared;
    };
    std::sort(shortlist.begin(), shortlist.end(),
              [&](const auto& a, const auto& b) { return gap(a) < gap(b); });
    shortlist.resize(options.candidates);
    ExpectSame(*hits, BruteForce(shortlist, query, options));
  }
}

// A shortlist as long as the database ranks every clip: the exact answer, filter and exclusion
// included.
TEST(DtwSearchTest, ApproximateSearchOverEveryClipIsExact) {
  std::mt19937_64 random(23);
  const std::vector<IndexedClipInfo> clips = RandomClips(random, 300);
  ClipIndex index;
  index.Reset(1, clips);
  for (const Rerank rerank : {Rerank::kDtwFeatures, Rerank::kDtwSymbols}) {
    for (int repeat = 0; repeat < 10; ++repeat) {
      const IndexedClipInfo& source = clips[random() % clips.size()];
      SearchQuery query{source.histogram, source.features, source.symbols};
      SearchOptions options;
      options.k = 7;
      options.rerank = rerank;
      options.candidates = 300;
      options.exclude = source.clip_id;
      if (repeat % 2 == 1) options.filter.label = "walk";
      auto hits = index.Search(query, options);
      ASSERT_TRUE(hits.ok());
      ExpectSame(*hits, BruteForce(clips, query, options));
    }
  }
}

TEST(DtwSearchTest, RejectsBadOptionsAndQueriesWithoutTheSequence) {
  ClipIndex index;
  SearchQuery query;
  SearchOptions options;
  EXPECT_EQ(index.Search(query, options).status().code(), absl::StatusCode::kInvalidArgument);
  const std::vector<FeaturePoint> features(3);
  query.features = features;
  EXPECT_TRUE(index.Search(query, options).ok());
  options.rerank = Rerank::kDtwSymbols;
  EXPECT_EQ(index.Search(query, options).status().code(), absl::StatusCode::kInvalidArgument);
  options.rerank = Rerank::kDtwFeatures;
  for (int k : {0, kMaxK + 1}) {
    options.k = k;
    EXPECT_EQ(index.Search(query, options).status().code(), absl::StatusCode::kInvalidArgument);
  }
  options.k = 10;
  options.band_fraction = 1.5;
  EXPECT_EQ(index.Search(query, options).status().code(), absl::StatusCode::kInvalidArgument);
  options.band_fraction = 0.2;
  options.threads = -1;
  EXPECT_EQ(index.Search(query, options).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace motionq::search
