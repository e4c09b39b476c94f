#include "search/subsequence_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <tuple>
#include <vector>

#include "core/dtw.h"
#include "core/internal/semantic_cube.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "search/internal/subsequence_dtw.h"
#include "tests/search/random_sequences.h"

namespace motionq::search {
namespace {

using internal::MakeSubsequenceBand;
using internal::SubsequenceBand;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

double Cost(const FeaturePoint& a, const FeaturePoint& b) {
  const float d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}
double Cost(Symbol a, Symbol b) { return motionq::internal::SymbolPartDistance(a, b); }

// The DTW distance of the query against x[first, first + length) over the band's cells, by a
// full matrix.
template <typename Point>
double RangeDistance(const std::vector<Point>& query, const std::vector<Point>& x, int first,
                     int length, const SubsequenceBand& band) {
  const int n = static_cast<int>(query.size());
  std::vector<std::vector<double>> d(n, std::vector<double>(length, kInfinity));
  const auto allowed = [&](int i, int j) { return j >= band.lo[i] && j <= band.hi[i]; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < length; ++j) {
      if (!allowed(i, j)) continue;
      double before = kInfinity;
      if (i == 0 && j == 0) before = 0;
      if (i > 0) before = std::min(before, d[i - 1][j]);
      if (j > 0) before = std::min(before, d[i][j - 1]);
      if (i > 0 && j > 0) before = std::min(before, d[i - 1][j - 1]);
      d[i][j] = before + Cost(query[i], x[first + j]);
    }
  }
  return d[n - 1][length - 1] / (n + length);
}

struct Expected {
  double distance;
  std::int64_t clip_id;
  int first, last;
  auto operator<=>(const Expected&) const = default;
};

// Every sub-range's distance, the greedy choice per clip and the merge, as the header defines
// them.
template <typename Point>
std::vector<Expected> BruteForce(const std::vector<Point>& query,
                                 const std::vector<std::vector<Point>>& clips,
                                 const SegmentSearchOptions& options) {
  const SubsequenceBand band =
      MakeSubsequenceBand(static_cast<int>(query.size()), options.min_length_ratio,
                          options.max_length_ratio, options.band_fraction);
  std::vector<Expected> all;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const int m = static_cast<int>(clips[c].size());
    std::vector<Expected> ranges;
    for (int first = 0; first < m; ++first) {
      for (int length = band.min_length; length <= band.max_length && first + length <= m;
           ++length) {
        const double distance = RangeDistance(query, clips[c], first, length, band);
        if (distance <= options.max_distance) {
          ranges.push_back({distance, static_cast<std::int64_t>(c), first, first + length - 1});
        }
      }
    }
    std::sort(ranges.begin(), ranges.end());
    std::vector<Expected> chosen;
    for (const Expected& range : ranges) {
      if (static_cast<int>(chosen.size()) == options.matches_per_clip) break;
      const bool overlaps = std::any_of(chosen.begin(), chosen.end(), [&](const Expected& taken) {
        return range.first <= taken.last && taken.first <= range.last;
      });
      if (!overlaps) chosen.push_back(range);
    }
    all.insert(all.end(), chosen.begin(), chosen.end());
  }
  std::sort(all.begin(), all.end());
  if (static_cast<int>(all.size()) > options.k) all.resize(options.k);
  return all;
}

std::vector<Expected> AsExpected(const std::vector<SegmentMatch>& matches) {
  std::vector<Expected> out;
  for (const SegmentMatch& match : matches) {
    out.push_back({match.distance, match.clip->clip_id, match.first_window, match.last_window});
  }
  return out;
}

// Clips of random motion with noisy, time-warped copies of `piece` inserted.
template <typename Point>
std::vector<std::vector<Point>> ClipsWithCopies(std::mt19937_64& random,
                                                const std::vector<Point>& piece, int count,
                                                int max_length);

template <>
std::vector<std::vector<FeaturePoint>> ClipsWithCopies(std::mt19937_64& random,
                                                       const std::vector<FeaturePoint>& piece,
                                                       int count, int max_length) {
  std::vector<std::vector<FeaturePoint>> clips;
  std::normal_distribution<float> noise(0.0f, 0.05f);
  std::uniform_real_distribution<double> warp(0.7, 1.4);
  for (int c = 0; c < count; ++c) {
    std::vector<FeaturePoint> clip = RandomWalk(random, 1 + random() % max_length);
    if (random() % 2 == 0) {
      const double rate = warp(random);
      const int length = std::max(1, static_cast<int>(std::lround(piece.size() * rate)));
      std::vector<FeaturePoint> copy;
      for (int j = 0; j < length; ++j) {
        FeaturePoint point = piece[std::min<std::size_t>(piece.size() - 1, j / rate)];
        for (float& x : point) x += noise(random);
        copy.push_back(point);
      }
      clip.insert(clip.begin() + random() % (clip.size() + 1), copy.begin(), copy.end());
    }
    clips.push_back(std::move(clip));
  }
  return clips;
}

template <>
std::vector<std::vector<Symbol>> ClipsWithCopies(std::mt19937_64& random,
                                                 const std::vector<Symbol>& piece, int count,
                                                 int max_length) {
  std::vector<std::vector<Symbol>> clips;
  for (int c = 0; c < count; ++c) {
    std::vector<Symbol> clip = RandomRuns(random, 1 + random() % max_length);
    if (random() % 2 == 0) {
      clip.insert(clip.begin() + random() % (clip.size() + 1), piece.begin(), piece.end());
    }
    clips.push_back(std::move(clip));
  }
  return clips;
}

template <typename Point>
std::vector<std::shared_ptr<const IndexedClipInfo>> Index(
    const std::vector<std::vector<Point>>& sequences) {
  std::vector<std::shared_ptr<const IndexedClipInfo>> clips;
  for (std::size_t c = 0; c < sequences.size(); ++c) {
    IndexedClipInfo clip;
    clip.clip_id = static_cast<std::int64_t>(c);
    clip.label = c % 3 == 0 ? "walk" : "jump";
    if constexpr (std::is_same_v<Point, Symbol>) {
      clip.symbols = sequences[c];
    } else {
      clip.features = sequences[c];
    }
    clips.push_back(std::make_shared<const IndexedClipInfo>(std::move(clip)));
  }
  return clips;
}

SegmentSearchOptions RandomOptions(std::mt19937_64& random) {
  SegmentSearchOptions options;
  const double bands[] = {0.0, 0.1, 0.3, 1.0};
  const double shortest[] = {0.5, 0.8, 1.0};
  const double longest[] = {1.0, 1.5, 2.0};
  options.band_fraction = bands[random() % 4];
  options.min_length_ratio = shortest[random() % 3];
  options.max_length_ratio = longest[random() % 3];
  options.k = 1 + random() % 12;
  options.matches_per_clip = 1 + random() % 4;
  return options;
}

template <typename Point>
void ExpectExactOverRandomClips(std::vector<Point> (*make)(std::mt19937_64&, int),
                                SegmentSequence sequence) {
  std::mt19937_64 random(17);
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE(trial);
    const std::vector<Point> query = make(random, 1 + random() % 14);
    const std::vector<std::vector<Point>> sequences = ClipsWithCopies(random, query, 6, 50);
    const auto clips = Index(sequences);
    SegmentSearchOptions options = RandomOptions(random);
    options.sequence = sequence;
    SearchQuery search_query;
    search_query.features = {};
    if constexpr (std::is_same_v<Point, Symbol>) {
      search_query.symbols = query;
    } else {
      search_query.features = query;
    }
    std::vector<Expected> expected = BruteForce(query, sequences, options);
    // A threshold between the found distances must cut the list there.
    if (trial % 3 == 0 && expected.size() >= 2) {
      options.max_distance = expected[expected.size() / 2].distance;
      expected = BruteForce(query, sequences, options);
    }
    SegmentSearchStats stats;
    absl::StatusOr<std::vector<SegmentMatch>> found =
        FindSegments(search_query, clips, options, &stats);
    ASSERT_TRUE(found.ok()) << found.status();
    EXPECT_EQ(AsExpected(*found), expected);
    EXPECT_LE(stats.clips_pruned, stats.clips);
    EXPECT_LE(stats.starts_pruned, stats.starts);

    SegmentSearchStats exhaustive_stats;
    const std::vector<SegmentMatch> exhaustive = internal::SearchSegments(
        search_query, clips, options, internal::Pruning::kExhaustive, &exhaustive_stats);
    EXPECT_EQ(AsExpected(exhaustive), expected);
    EXPECT_EQ(exhaustive_stats.clips_pruned + exhaustive_stats.starts_pruned, 0);
    // One match per clip follows each start once: every cell of every start.
    if (options.matches_per_clip == 1) {
      EXPECT_EQ(exhaustive_stats.cells, exhaustive_stats.exhaustive_cells);
    }
  }
}

TEST(FindSegmentsTest, FeaturesEqualBruteForceOverEverySubRange) {
  ExpectExactOverRandomClips<FeaturePoint>(&RandomWalk, SegmentSequence::kFeatures);
}

TEST(FindSegmentsTest, SymbolsEqualBruteForceOverEverySubRange) {
  ExpectExactOverRandomClips<Symbol>(&RandomRuns, SegmentSequence::kSymbols);
}

TEST(FindSegmentsTest, WithoutBandDistancesAreDtwDistancesOfTheRanges) {
  std::mt19937_64 random(5);
  const std::vector<FeaturePoint> query = RandomWalk(random, 12);
  const std::vector<std::vector<FeaturePoint>> sequences = ClipsWithCopies(random, query, 8, 80);
  const auto clips = Index(sequences);
  SegmentSearchOptions options;
  options.band_fraction = 1;
  options.k = 30;
  options.matches_per_clip = 5;
  SearchQuery search_query;
  search_query.features = query;
  absl::StatusOr<std::vector<SegmentMatch>> found = FindSegments(search_query, clips, options);
  ASSERT_TRUE(found.ok()) << found.status();
  ASSERT_FALSE(found->empty());
  for (const SegmentMatch& match : *found) {
    const std::vector<FeaturePoint>& x = sequences[match.clip->clip_id];
    const std::span<const FeaturePoint> range(x.data() + match.first_window,
                                              match.last_window - match.first_window + 1);
    EXPECT_EQ(match.distance, DtwDistance(query, range));
  }
}

TEST(FindSegmentsTest, FindsEveryExactCopyAtDistanceZero) {
  std::mt19937_64 random(9);
  const std::vector<FeaturePoint> piece = RandomWalk(random, 10);
  std::vector<FeaturePoint> clip;
  std::vector<int> starts;
  for (int copy = 0; copy < 4; ++copy) {
    const std::vector<FeaturePoint> between = RandomWalk(random, 15 + copy);
    clip.insert(clip.end(), between.begin(), between.end());
    starts.push_back(static_cast<int>(clip.size()));
    clip.insert(clip.end(), piece.begin(), piece.end());
  }
  const auto clips = Index<FeaturePoint>({clip});
  SearchQuery query;
  query.features = piece;
  SegmentSearchOptions options;
  options.max_distance = 0;
  absl::StatusOr<std::vector<SegmentMatch>> found = FindSegments(query, clips, options);
  ASSERT_TRUE(found.ok()) << found.status();
  std::vector<int> found_starts;
  for (const SegmentMatch& match : *found) {
    EXPECT_EQ(match.distance, 0);
    EXPECT_EQ(match.last_window - match.first_window + 1, 10);
    found_starts.push_back(match.first_window);
  }
  std::sort(found_starts.begin(), found_starts.end());
  EXPECT_EQ(found_starts, starts);
}

TEST(FindSegmentsTest, FilterAndPerClipLimit) {
  std::mt19937_64 random(3);
  const std::vector<FeaturePoint> query = RandomWalk(random, 8);
  const std::vector<std::vector<FeaturePoint>> sequences = ClipsWithCopies(random, query, 9, 60);
  const auto clips = Index(sequences);
  SegmentSearchOptions options;
  options.k = 100;
  options.matches_per_clip = 2;
  options.filter.label = "walk";
  SearchQuery search_query;
  search_query.features = query;
  absl::StatusOr<std::vector<SegmentMatch>> found = FindSegments(search_query, clips, options);
  ASSERT_TRUE(found.ok()) << found.status();
  ASSERT_FALSE(found->empty());
  std::map<std::int64_t, int> per_clip;
  for (const SegmentMatch& match : *found) {
    EXPECT_EQ(match.clip->label, "walk");
    ++per_clip[match.clip->clip_id];
  }
  for (const auto& [id, count] : per_clip) EXPECT_LE(count, 2) << id;
  // Every walk clip long enough has its two matches.
  EXPECT_EQ(AsExpected(*found),
            BruteForce(
                query,
                [&] {
                  std::vector<std::vector<FeaturePoint>> walks;
                  for (std::size_t c = 0; c < sequences.size(); ++c) {
                    walks.push_back(c % 3 == 0 ? sequences[c] : std::vector<FeaturePoint>{});
                  }
                  return walks;
                }(),
                options));
}

TEST(CutAtDistanceJumpTest, EndsBeforeTheFirstMatchMoreThanHalfAgainAsFar) {
  const auto clip = std::make_shared<const IndexedClipInfo>();
  const auto matches_at = [&](std::vector<double> distances) {
    std::vector<SegmentMatch> matches;
    for (double distance : distances) matches.push_back({clip, 0, 0, distance});
    return matches;
  };
  const auto count_after_cut = [&](std::vector<double> distances) {
    std::vector<SegmentMatch> matches = matches_at(std::move(distances));
    CutAtDistanceJump(matches);
    return matches.size();
  };
  // The query's own place (0), five repetitions, then the rest of the clip.
  EXPECT_EQ(count_after_cut({0, 0.06, 0.07, 0.08, 0.09, 0.1, 0.31, 0.33}), 6u);
  EXPECT_EQ(count_after_cut({0.06, 0.07, 0.08, 0.09, 0.1, 0.31, 0.33}), 5u);
  EXPECT_EQ(count_after_cut({0.2, 0.3, 0.44}), 3u);  // under 1.5x is no jump
  EXPECT_EQ(count_after_cut({0.2, 0.31}), 1u);
  EXPECT_EQ(count_after_cut({0, 0, 0.5}), 3u);  // nothing above 0 to compare with
  EXPECT_EQ(count_after_cut({}), 0u);
}

TEST(SubsequenceBandTest, UnionOfTheWholeClipBandsOverTheAllowedLengths) {
  // n = 10, b = 0.2 (2 windows of slack), lengths 5..20.
  const SubsequenceBand band = MakeSubsequenceBand(10, 0.5, 2.0, 0.2);
  EXPECT_EQ(band.min_length, 5);
  EXPECT_EQ(band.max_length, 20);
  // lo[i] = ceil(0.5 (i - 2)) clamped to [0, i]; hi[i] = floor(2 (i + 2)) clamped to 19.
  EXPECT_THAT(band.lo, testing::ElementsAre(0, 0, 0, 1, 1, 2, 2, 3, 3, 4));
  EXPECT_THAT(band.hi, testing::ElementsAre(4, 6, 8, 10, 12, 14, 16, 18, 19, 19));

  const SubsequenceBand none = MakeSubsequenceBand(4, 0.5, 1.5, 1.0);
  EXPECT_EQ(none.min_length, 2);
  EXPECT_EQ(none.max_length, 6);
  EXPECT_THAT(none.lo, testing::Each(0));
  EXPECT_THAT(none.hi, testing::Each(5));

  // Band 0 with equal lengths: the diagonal only.
  const SubsequenceBand diagonal = MakeSubsequenceBand(5, 1.0, 1.0, 0.0);
  EXPECT_EQ(diagonal.lo, diagonal.hi);
  EXPECT_THAT(diagonal.lo, testing::ElementsAre(0, 1, 2, 3, 4));
}

TEST(FindSegmentsTest, RejectsOptionsOutOfRangeNamingThem) {
  const std::vector<FeaturePoint> points(4, FeaturePoint{0, 0, 0});
  SearchQuery query;
  query.features = points;
  const std::vector<std::shared_ptr<const IndexedClipInfo>> clips;
  const auto error = [&](const SegmentSearchOptions& options) {
    return FindSegments(query, clips, options).status();
  };
  SegmentSearchOptions options;
  options.k = 0;
  EXPECT_THAT(error(options).message(), testing::HasSubstr("k must be between"));
  options = {};
  options.matches_per_clip = 0;
  EXPECT_THAT(error(options).message(), testing::HasSubstr("matches per clip"));
  options = {};
  options.min_length_ratio = 0;
  EXPECT_THAT(error(options).message(), testing::HasSubstr("shortest match"));
  options = {};
  options.max_length_ratio = 0.9;
  EXPECT_THAT(error(options).message(), testing::HasSubstr("longest match"));
  options = {};
  options.band_fraction = -0.1;
  EXPECT_THAT(error(options).message(), testing::HasSubstr("band"));
  options = {};
  options.max_distance = std::nan("");
  EXPECT_THAT(error(options).message(), testing::HasSubstr("distance threshold"));
  options = {};
  options.sequence = SegmentSequence::kSymbols;
  EXPECT_EQ(error(options).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(error(options).message(), testing::HasSubstr("no symbols"));
}

}  // namespace
}  // namespace motionq::search
