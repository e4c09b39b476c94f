// Exact DTW search against brute force: every clip's DtwDistance, sorted by (distance, id).
#include <gtest/gtest.h>

#include <algorithm>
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

TEST(DtwSearchTest, ApproximateSearchRanksItsHistogramCandidatesByDtw) {
  std::mt19937_64 random(22);
  std::vector<IndexedClipInfo> clips = RandomClips(random, 200);
  for (IndexedClipInfo& clip : clips) {
    clip.histogram = {};
    clip.histogram[clip.clip_id % kSymbolCount] = 1;
  }
  ClipIndex index;
  index.Reset(1, clips);
  SearchQuery query;
  query.histogram[3] = 1;  // candidates: the clips whose id is 3 mod 8, at histogram distance 0
  query.features = clips[0].features;
  SearchOptions options;
  options.k = 5;
  options.metric = HistogramMetric::kL1;
  options.candidates = 20;
  auto hits = index.Search(query, options);
  ASSERT_TRUE(hits.ok());
  std::vector<IndexedClipInfo> candidates;
  for (const IndexedClipInfo& clip : clips) {
    if (clip.clip_id % kSymbolCount == 3 && candidates.size() < 20) candidates.push_back(clip);
  }
  ExpectSame(*hits, BruteForce(candidates, query, options));
  for (const SearchHit& hit : *hits) EXPECT_EQ(hit.histogram_distance, 0.0);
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
