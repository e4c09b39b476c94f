#include "search/internal/segment_summaries.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/dtw.h"
#include "search/internal/range_boxes.h"
#include "tests/search/random_sequences.h"

namespace motionq::search::internal {
namespace {

constexpr double kBands[] = {0.0, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0};

TEST(RangeBoxesTest, EqualTheDirectMinimaAndMaxima) {
  std::mt19937_64 random(13);
  for (int trial = 0; trial < 200; ++trial) {
    const auto points = RandomWalk(random, 1 + random() % 100);
    const int m = static_cast<int>(points.size());
    const RangeBoxes ranges(points);
    for (int check = 0; check < 50; ++check) {
      const int first = random() % m;
      const int last = first + random() % (m - first);
      const Box box = ranges.Of(first, last);
      for (int d = 0; d < 3; ++d) {
        float low = points[first][d], high = low;
        for (int j = first; j <= last; ++j) {
          low = std::min(low, points[j][d]);
          high = std::max(high, points[j][d]);
        }
        ASSERT_EQ(box.lo[d], low);
        ASSERT_EQ(box.hi[d], high);
      }
    }
  }
}

// `count` clips of random walks and runs, ids 0..count-1, each added to `summaries`. The
// vector is not resized afterwards: the summaries keep the clips' addresses.
std::vector<IndexedClipInfo> AddRandomClips(std::mt19937_64& random, int count,
                                            SegmentSummaries& summaries) {
  std::vector<IndexedClipInfo> clips(count);
  for (int id = 0; id < count; ++id) {
    const int length = RandomLength(random);
    clips[id].clip_id = id;
    clips[id].features = RandomWalk(random, length);
    clips[id].symbols = RandomRuns(random, length);
    summaries.Add(clips[id]);
  }
  return clips;
}

// Summary bounds are floats: they may exceed the distance by their rounding, which the search's
// relative margin of 1e-4 absorbs.
TEST(SegmentSummariesTest, BoundsNeverExceedTheDtwDistance) {
  std::mt19937_64 random(14);
  SegmentSummaries summaries;
  const std::vector<IndexedClipInfo> clips = AddRandomClips(random, 300, summaries);
  // Removals move lanes around; the moved clips must keep their own summaries.
  for (int id = 0; id < 300; id += 7) ASSERT_TRUE(summaries.Remove(id));
  EXPECT_FALSE(summaries.Remove(0));
  WorkerPool serial(0);
  int tight = 0, tight_symbols = 0, pairs = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const int length = RandomLength(random);
    const auto query = RandomWalk(random, length);
    const auto query_symbols = RandomRuns(random, length);
    for (double band : kBands) {
      std::vector<ScreenedClip> screened, screened_symbols;
      summaries.FeatureBounds(query, band, screened, serial, 1);
      summaries.SymbolBounds(query_symbols, band, screened_symbols, serial, 1);
      ASSERT_EQ(screened.size(), summaries.size());
      ASSERT_EQ(screened_symbols.size(), summaries.size());
      for (const ScreenedClip& clip : screened) {
        ASSERT_NE(clip.id % 7, 0);
        ASSERT_EQ(clip.clip, &clips[clip.id]);  // also for the clips moved by the removals
        const double dtw = DtwDistance(std::span<const FeaturePoint>(query),
                                       std::span<const FeaturePoint>(clips[clip.id].features),
                                       DtwOptions{.band_fraction = band});
        ASSERT_LE(clip.bound, dtw * (1 + 1e-5))
            << "n " << length << " m " << clips[clip.id].features.size() << " band " << band;
        tight += clip.bound > 0.3 * dtw;
        ++pairs;
      }
      for (const ScreenedClip& clip : screened_symbols) {
        ASSERT_EQ(clip.clip, &clips[clip.id]);
        const double dtw = DtwDistance(std::span<const Symbol>(query_symbols),
                                       std::span<const Symbol>(clips[clip.id].symbols),
                                       DtwOptions{.band_fraction = band});
        ASSERT_LE(clip.bound, dtw * (1 + 1e-5));
        tight_symbols += clip.bound > 0;
      }
    }
  }
  // Not vacuous: on random walks the bound is often a good part of the distance.
  EXPECT_GT(tight, pairs / 4);
  EXPECT_GT(tight_symbols, pairs / 10);
}

// Several threads share out the blocks; every clip keeps its place and its bound.
TEST(SegmentSummariesTest, ThreadsGiveTheSerialBounds) {
  std::mt19937_64 random(15);
  SegmentSummaries summaries;
  const std::vector<IndexedClipInfo> clips = AddRandomClips(random, 5000, summaries);
  WorkerPool pool(3);
  const auto query = RandomWalk(random, 80);
  const auto query_symbols = RandomRuns(random, 80);
  const auto same = [](const std::vector<ScreenedClip>& a, const std::vector<ScreenedClip>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].id, b[i].id) << i;
      ASSERT_EQ(a[i].bound, b[i].bound) << i;
      ASSERT_EQ(a[i].clip, b[i].clip) << i;
    }
  };
  // Appended after what `out` holds.
  std::vector<ScreenedClip> serial(1), parallel(1);
  summaries.FeatureBounds(query, 0.2, serial, pool, 1);
  summaries.FeatureBounds(query, 0.2, parallel, pool, 4);
  ASSERT_EQ(serial.size(), 5001u);
  same(serial, parallel);
  serial.assign(1, {}), parallel.assign(1, {});
  summaries.SymbolBounds(query_symbols, 0.2, serial, pool, 1);
  summaries.SymbolBounds(query_symbols, 0.2, parallel, pool, 4);
  ASSERT_EQ(serial.size(), 5001u);
  same(serial, parallel);
}

// The kernel of each instruction set this CPU supports gives the baseline's bounds, bit for bit.
TEST(SegmentSummariesTest, EveryInstructionSetGivesTheSameBounds) {
  std::mt19937_64 random(16);
  SegmentSummaries summaries;
  const std::vector<IndexedClipInfo> clips = AddRandomClips(random, 500, summaries);
  WorkerPool serial(0);
  for (int trial = 0; trial < 4; ++trial) {
    const auto query = RandomWalk(random, RandomLength(random));
    const double band = kBands[(2 * trial + 3) % std::size(kBands)];
    std::vector<ScreenedClip> baseline;
    summaries.FeatureBounds(query, band, baseline, serial, 1, InstructionSet::kBaseline);
    for (InstructionSet instruction_set : SupportedInstructionSets()) {
      std::vector<ScreenedClip> bounds;
      summaries.FeatureBounds(query, band, bounds, serial, 1, instruction_set);
      ASSERT_EQ(bounds.size(), baseline.size());
      for (std::size_t i = 0; i < bounds.size(); ++i) {
        ASSERT_EQ(bounds[i].id, baseline[i].id);
        ASSERT_EQ(bounds[i].bound, baseline[i].bound)
            << InstructionSetName(instruction_set) << " clip " << bounds[i].id;
      }
    }
  }
}

}  // namespace
}  // namespace motionq::search::internal
