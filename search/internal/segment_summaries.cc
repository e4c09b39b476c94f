#include "search/internal/segment_summaries.h"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "core/internal/semantic_cube.h"
#include "search/internal/lane_vectors.h"
#include "search/internal/range_boxes.h"

namespace motionq::search::internal {
namespace {

constexpr int kSegments = SegmentSummaries::kSegments;
constexpr int kSlices = SegmentSummaries::kQuerySlices;
constexpr int kLanes = SegmentSummaries::kLanes;
constexpr int kGroups = SegmentSummaries::kGroups;
// Blocks a thread takes at a time in a bound pass.
constexpr std::size_t kBlocksPerTake = 32;
// The shortest clip of each group: about sqrt(2) apart, so that a group's reach is close to that of
// each of its clips.
constexpr std::array<int, kGroups> kGroupLength = {1,  2,  3,  4,  5,  7,   9,   12,  17,
                                                   23, 33, 46, 65, 91, 129, 182, 257, 363};
// Unions of consecutive segments are made of entries computed per block (van Herk and
// Gil-Werman's runs): the segments are cut into runs of a length chosen per query and group;
// entry s unites segment s with the rest of its run, entry kSegments + s with the start of its
// run, and kEmptyEntry is empty.
constexpr int kEntries = 2 * kSegments + 1;
constexpr int kEmptyEntry = 2 * kSegments;
constexpr float kEmptyLo = std::numeric_limits<float>::max();
constexpr float kEmptyHi = -std::numeric_limits<float>::max();
// Gaps are capped so that an empty segment's (0 windows times a huge gap) stays 0.
constexpr float kGapCap = 1e18f;

int SegmentOf(int window, int length) {
  return length == 1 ? 0 : std::min(kSegments - 1, kSegments * window / (length - 1));
}
int SliceOf(int row, int rows) {
  return rows == 1 ? 0 : std::min(kSlices - 1, kSlices * row / (rows - 1));
}

constexpr int kProfileSlices = SegmentSummaries::kProfileSlices;
static_assert(kSegments % kProfileSlices == 0);

using Profile = SegmentSummaries::Profile;

// The mean point of each profile slice (whole segments) of a non-empty sequence, as
// coordinate(point, d) reads it; a slice no window falls in (short clips) takes the window
// nearest its middle.
template <typename Point, typename Coordinate>
Profile ProfileOf(std::span<const Point> points, const Coordinate& coordinate) {
  const int length = static_cast<int>(points.size());
  double sum[kProfileSlices][3] = {};
  int count[kProfileSlices] = {};
  for (int j = 0; j < length; ++j) {
    const int s = SegmentOf(j, length) / (kSegments / kProfileSlices);
    ++count[s];
    for (int d = 0; d < 3; ++d) sum[s][d] += coordinate(points[j], d);
  }
  Profile profile;
  for (int s = 0; s < kProfileSlices; ++s) {
    const int middle = static_cast<int>((length - 1) * (s + 0.5) / kProfileSlices + 0.5);
    for (int d = 0; d < 3; ++d) {
      const double mean = count[s] > 0 ? sum[s][d] / count[s] : coordinate(points[middle], d);
      profile[s][d] = static_cast<std::int16_t>(
          std::lround(std::clamp(mean * SegmentSummaries::kProfileScale, -32767.0, 32767.0)));
    }
  }
  return profile;
}

float FeatureCoordinate(const FeaturePoint& point, int d) { return point[d]; }
float SymbolCoordinate(Symbol symbol, int d) {
  return motionq::internal::SymbolPartValue(symbol, d);
}

// The profile distance of each lane of a block to the query's profile; inlined into a function
// per instruction set, whose vector width the loops over lanes take.
template <bool kEuclidean>
[[gnu::always_inline]] inline void BlockProfileDistances(const std::int16_t (*profile)[3][kLanes],
                                                         const Profile& query, float* out) {
  float total[kLanes] = {};
  for (int s = 0; s < kProfileSlices; ++s) {
    float slice[kLanes] = {};
    for (int d = 0; d < 3; ++d) {
      for (int l = 0; l < kLanes; ++l) {
        const float gap = static_cast<float>(profile[s][d][l] - query[s][d]);
        slice[l] += kEuclidean ? gap * gap : std::abs(gap);
      }
    }
    for (int l = 0; l < kLanes; ++l) total[l] += kEuclidean ? std::sqrt(slice[l]) : slice[l];
  }
  for (int l = 0; l < kLanes; ++l) {
    out[l] = total[l] / (kProfileSlices * SegmentSummaries::kProfileScale);
  }
}

template <bool kEuclidean>
[[gnu::target("avx512f")]] void BlockProfileDistancesAvx512(
    const std::int16_t (*profile)[3][kLanes], const Profile& query, float* out) {
  BlockProfileDistances<kEuclidean>(profile, query, out);
}
template <bool kEuclidean>
[[gnu::target("avx2")]] void BlockProfileDistancesAvx2(const std::int16_t (*profile)[3][kLanes],
                                                       const Profile& query, float* out) {
  BlockProfileDistances<kEuclidean>(profile, query, out);
}
template <bool kEuclidean>
void BlockProfileDistancesBaseline(const std::int16_t (*profile)[3][kLanes], const Profile& query,
                                   float* out) {
  BlockProfileDistances<kEuclidean>(profile, query, out);
}

std::uint8_t SymbolBits(Symbol symbol) {
  const auto& active = motionq::internal::kSymbolActiveParts[static_cast<int>(symbol)];
  std::uint8_t bits = 0;
  for (int d = 0; d < 3; ++d) bits |= 1 << (2 * d + (active[d] ? 1 : 0));
  return bits;
}

// How far, in normalised time, a row of an n-row query and a window of a clip of at least
// `min_length` windows may be apart and still be aligned; +infinity when anything goes.
double Reach(int n, int min_length, double band_fraction) {
  if (n == 1 || min_length <= 2 || band_fraction >= 1.0) {
    return std::numeric_limits<double>::infinity();
  }
  return band_fraction + 1.0 / (n - 1) + 1.0 / (min_length - 1) + 1e-9;
}

// One slice's part of the bound: its rows, and the union of segments within its reach as the
// union of two entries.
struct SliceTerm {
  float rows = 0;
  int entries[2] = {kEmptyEntry, kEmptyEntry};
};

// The slices' terms for the clips of one group (of at least `min_length` windows), and the run
// length their entries assume.
struct SliceTerms {
  SliceTerm terms[kSlices];
  int count = 0;
  int run = kSegments;
};

// Every slice reaches the same width of segments, give or take one, except where its reach is
// cut by the clip's ends; with runs as long as the narrowest of the uncut, no union spans more
// than two runs, and a union within one run starts or ends it.
void MakeSliceTerms(const int* slice_rows, int n, int min_length, double band_fraction,
                    SliceTerms& out) {
  int first[kSlices], last[kSlices];
  out.count = 0;
  out.run = kSegments;
  const double reach = Reach(n, min_length, band_fraction);
  for (int r = 0; r < kSlices; ++r) {
    if (slice_rows[r] == 0) continue;
    int& f = first[out.count];
    int& l = last[out.count];
    f = 0;
    l = kSegments - 1;
    if (std::isfinite(reach)) {
      const int from = static_cast<int>(std::floor((double(r) / kSlices - reach) * kSegments));
      const int to = static_cast<int>(std::floor((double(r + 1) / kSlices + reach) * kSegments));
      f = std::clamp(from, 0, kSegments - 1);
      l = std::clamp(to, 0, kSegments - 1);
      if (from >= 0 && to < kSegments) out.run = std::min(out.run, l - f + 1);
    }
    out.terms[out.count++].rows = static_cast<float>(slice_rows[r]);
  }
  const auto write_entries = [&](int run) {
    for (int t = 0; t < out.count; ++t) {
      const int f = first[t], l = last[t];
      const int run_start = l / run * run, run_end = std::min(kSegments, run_start + run) - 1;
      int(&entries)[2] = out.terms[t].entries;
      entries[1] = kEmptyEntry;
      if (l / run == f / run + 1) {
        entries[0] = f;
        entries[1] = kSegments + l;
      } else if (l / run == f / run && f == run_start) {
        entries[0] = kSegments + l;
      } else if (l / run == f / run && l == run_end) {
        entries[0] = f;
      } else {
        return false;
      }
    }
    return true;
  };
  // Should the reasoning above fail, one run: each union widened to start at segment 0, which
  // only lowers the bound.
  if (!write_entries(out.run)) {
    out.run = kSegments;
    for (int t = 0; t < out.count; ++t) {
      out.terms[t].entries[0] = kSegments + last[t];
      out.terms[t].entries[1] = kEmptyEntry;
    }
  }
}

// A block's entries (see kEntries) for the run length of a group's terms.
struct BlockTable {
  float lo[kEntries][3][kLanes];
  float hi[kEntries][3][kLanes];
};

// The query's side of the bound for one group: its slices, and its envelope over the rows
// within reach of each clip segment.
struct QueryTerms {
  SliceTerms slices;
  const float (*slice_lo)[3] = nullptr;
  const float (*slice_hi)[3] = nullptr;
  const int* slice_of_term = nullptr;
  float envelope_lo[kSegments][3], envelope_hi[kSegments][3];
  float length = 0;
};

// The bounds of one block's lanes, in vector registers of kBytes.
template <int kBytes>
[[gnu::always_inline]] inline void BlockFeatureBounds(const float (*lo)[3][kLanes],
                                                      const float (*hi)[3][kLanes],
                                                      const float (*count)[kLanes],
                                                      const float* length, const QueryTerms& query,
                                                      BlockTable& table, float* out) {
  using Floats = Lanes<float, kLanes, kBytes>;
  const Floats zero = Floats::All(0), gap_cap = Floats::All(kGapCap);
  // The distance of a box's lanes from the query's box [qlo, qhi], squared and summed over d.
  alignas(64) float squared[kLanes];
  // Columns: each segment's box against the query's envelope within its reach.
  float columns[kLanes] = {};
  for (int s = 0; s < kSegments; ++s) {
    Floats sum = zero;
    for (int d = 0; d < 3; ++d) {
      const Floats qlo = Floats::All(query.envelope_lo[s][d]);
      const Floats qhi = Floats::All(query.envelope_hi[s][d]);
      // An empty segment (count 0) has an empty box; its gap is huge, kept finite.
      const Floats gap =
          Min(Max(zero, Max(qlo - Floats::Load(hi[s][d]), Floats::Load(lo[s][d]) - qhi)), gap_cap);
      sum = sum + gap * gap;
    }
    sum.Store(squared);
    for (int l = 0; l < kLanes; ++l) columns[l] += count[s][l] * std::sqrt(squared[l]);
  }
  const SliceTerm* terms = query.slices.terms;
  const int term_count = query.slices.count;
  const float(*slice_lo)[3] = query.slice_lo;
  const float(*slice_hi)[3] = query.slice_hi;
  const int* slice_of_term = query.slice_of_term;
  const int run = query.slices.run;
  for (int start = 0; start < kSegments; start += run) {
    const int end = std::min(kSegments, start + run);
    for (int d = 0; d < 3; ++d) {
      Floats::Load(lo[start][d]).Store(table.lo[kSegments + start][d]);
      Floats::Load(hi[start][d]).Store(table.hi[kSegments + start][d]);
      Floats::Load(lo[end - 1][d]).Store(table.lo[end - 1][d]);
      Floats::Load(hi[end - 1][d]).Store(table.hi[end - 1][d]);
    }
    for (int s = start + 1; s < end; ++s) {
      for (int d = 0; d < 3; ++d) {
        Min(Floats::Load(table.lo[kSegments + s - 1][d]), Floats::Load(lo[s][d]))
            .Store(table.lo[kSegments + s][d]);
        Max(Floats::Load(table.hi[kSegments + s - 1][d]), Floats::Load(hi[s][d]))
            .Store(table.hi[kSegments + s][d]);
      }
    }
    for (int s = end - 2; s >= start; --s) {
      for (int d = 0; d < 3; ++d) {
        Min(Floats::Load(table.lo[s + 1][d]), Floats::Load(lo[s][d])).Store(table.lo[s][d]);
        Max(Floats::Load(table.hi[s + 1][d]), Floats::Load(hi[s][d])).Store(table.hi[s][d]);
      }
    }
  }
  float total[kLanes] = {};
  for (int t = 0; t < term_count; ++t) {
    const SliceTerm& term = terms[t];
    const int r = slice_of_term[t];
    Floats sum = zero;
    for (int d = 0; d < 3; ++d) {
      const Floats union_lo = Min(Floats::Load(table.lo[term.entries[0]][d]),
                                  Floats::Load(table.lo[term.entries[1]][d]));
      const Floats union_hi = Max(Floats::Load(table.hi[term.entries[0]][d]),
                                  Floats::Load(table.hi[term.entries[1]][d]));
      const Floats qlo = Floats::All(slice_lo[r][d]), qhi = Floats::All(slice_hi[r][d]);
      const Floats gap = Max(zero, Max(qlo - union_hi, union_lo - qhi));
      sum = sum + gap * gap;
    }
    sum.Store(squared);
    for (int l = 0; l < kLanes; ++l) total[l] += term.rows * std::sqrt(squared[l]);
  }
  for (int l = 0; l < kLanes; ++l) {
    out[l] = std::max(total[l], columns[l]) / (query.length + length[l]);
  }
}

// The kernel compiled for each instruction set, with its register width.
using BlockFeatureBoundsKernel = void (*)(const float (*)[3][kLanes], const float (*)[3][kLanes],
                                          const float (*)[kLanes], const float*, const QueryTerms&,
                                          BlockTable&, float*);
[[gnu::target("avx512f")]] void BlockFeatureBoundsAvx512(
    const float (*lo)[3][kLanes], const float (*hi)[3][kLanes], const float (*count)[kLanes],
    const float* length, const QueryTerms& query, BlockTable& table, float* out) {
  BlockFeatureBounds<RegisterBytes(InstructionSet::kAvx512)>(lo, hi, count, length, query, table,
                                                             out);
}
[[gnu::target("avx2")]] void BlockFeatureBoundsAvx2(const float (*lo)[3][kLanes],
                                                    const float (*hi)[3][kLanes],
                                                    const float (*count)[kLanes],
                                                    const float* length, const QueryTerms& query,
                                                    BlockTable& table, float* out) {
  BlockFeatureBounds<RegisterBytes(InstructionSet::kAvx2)>(lo, hi, count, length, query, table,
                                                           out);
}
void BlockFeatureBoundsBaseline(const float (*lo)[3][kLanes], const float (*hi)[3][kLanes],
                                const float (*count)[kLanes], const float* length,
                                const QueryTerms& query, BlockTable& table, float* out) {
  BlockFeatureBounds<RegisterBytes(InstructionSet::kBaseline)>(lo, hi, count, length, query, table,
                                                               out);
}

}  // namespace

int SegmentSummaries::GroupOf(int length) {
  int group = kGroups - 1;
  while (length < kGroupLength[group]) --group;
  return group;
}

void SegmentSummaries::ClearLane(Group& group, std::size_t lane) {
  Block& block = group.blocks[lane / kLanes];
  const std::size_t l = lane % kLanes;
  for (int s = 0; s < kSegments; ++s) {
    for (int d = 0; d < 3; ++d) {
      block.lo[s][d][l] = kEmptyLo;
      block.hi[s][d][l] = kEmptyHi;
    }
    block.symbols[s][l] = 0;
    block.count[s][l] = 0;
  }
  for (int s = 0; s < kProfileSlices; ++s) {
    for (int d = 0; d < 3; ++d) {
      group.feature_profiles[lane / kLanes].mean[s][d][l] = 0;
      group.symbol_profiles[lane / kLanes].mean[s][d][l] = 0;
    }
  }
  block.length[l] = 1;
}

void SegmentSummaries::WriteLane(Group& group, std::size_t lane,
                                 std::span<const FeaturePoint> features,
                                 std::span<const Symbol> symbols) {
  Block& block = group.blocks[lane / kLanes];
  const std::size_t l = lane % kLanes;
  ClearLane(group, lane);
  const int length = static_cast<int>(features.size());
  const bool with_symbols = symbols.size() == features.size();
  for (int j = 0; j < length; ++j) {
    const int s = SegmentOf(j, length);
    for (int d = 0; d < 3; ++d) {
      block.lo[s][d][l] = std::min(block.lo[s][d][l], features[j][d]);
      block.hi[s][d][l] = std::max(block.hi[s][d][l], features[j][d]);
    }
    block.count[s][l] += 1;
    // Without symbols every value may occur.
    block.symbols[s][l] |= with_symbols ? SymbolBits(symbols[j]) : 0x3f;
  }
  block.length[l] = static_cast<float>(length);
  const Profile feature_profile = ProfileOf(features, FeatureCoordinate);
  const Profile symbol_profile = with_symbols ? ProfileOf(symbols, SymbolCoordinate) : Profile{};
  for (int s = 0; s < kProfileSlices; ++s) {
    for (int d = 0; d < 3; ++d) {
      group.feature_profiles[lane / kLanes].mean[s][d][l] = feature_profile[s][d];
      group.symbol_profiles[lane / kLanes].mean[s][d][l] = symbol_profile[s][d];
    }
  }
}

void SegmentSummaries::CopyLane(Group& group, std::size_t from, std::size_t to) {
  const Block& a = group.blocks[from / kLanes];
  Block& b = group.blocks[to / kLanes];
  const std::size_t i = from % kLanes, o = to % kLanes;
  for (int s = 0; s < kSegments; ++s) {
    for (int d = 0; d < 3; ++d) {
      b.lo[s][d][o] = a.lo[s][d][i];
      b.hi[s][d][o] = a.hi[s][d][i];
    }
    b.symbols[s][o] = a.symbols[s][i];
    b.count[s][o] = a.count[s][i];
  }
  for (int s = 0; s < kProfileSlices; ++s) {
    for (int d = 0; d < 3; ++d) {
      for (auto* profiles : {&group.feature_profiles, &group.symbol_profiles}) {
        (*profiles)[to / kLanes].mean[s][d][o] = (*profiles)[from / kLanes].mean[s][d][i];
      }
    }
  }
  b.length[o] = a.length[i];
  group.ids[to] = group.ids[from];
  group.clips[to] = group.clips[from];
  where_[group.ids[to]].lane = to;
}

void SegmentSummaries::Add(const IndexedClipInfo& clip) {
  const std::int64_t id = clip.clip_id;
  const std::span<const FeaturePoint> features = clip.features;
  Remove(id);
  if (features.empty()) return;
  const int g = GroupOf(static_cast<int>(features.size()));
  Group& group = groups_[g];
  const std::size_t lane = group.ids.size();
  if (lane % kLanes == 0) {
    group.blocks.emplace_back();
    group.feature_profiles.emplace_back();
    group.symbol_profiles.emplace_back();
    for (std::size_t l = 0; l < kLanes; ++l) ClearLane(group, lane + l);
  }
  group.ids.push_back(id);
  group.clips.push_back(&clip);
  WriteLane(group, lane, features, clip.symbols);
  where_[id] = Slot{g, lane};
}

bool SegmentSummaries::Remove(std::int64_t id) {
  auto it = where_.find(id);
  if (it == where_.end()) return false;
  const Slot slot = it->second;
  where_.erase(it);
  Group& group = groups_[slot.group];
  const std::size_t last = group.ids.size() - 1;
  if (slot.lane != last) CopyLane(group, last, slot.lane);
  ClearLane(group, last);
  group.ids.pop_back();
  group.clips.pop_back();
  if (group.ids.size() % kLanes == 0) {
    group.blocks.pop_back();
    group.feature_profiles.pop_back();
    group.symbol_profiles.pop_back();
  }
  return true;
}

void SegmentSummaries::Clear() {
  for (Group& group : groups_) {
    group.blocks.clear();
    group.feature_profiles.clear();
    group.symbol_profiles.clear();
    group.ids.clear();
    group.clips.clear();
  }
  where_.clear();
}

void SegmentSummaries::Reserve(std::span<const IndexedClipInfo> clips) {
  std::array<std::size_t, kGroups> lanes{};
  std::size_t stored = 0;
  for (const IndexedClipInfo& clip : clips) {
    if (clip.features.empty()) continue;
    ++lanes[GroupOf(static_cast<int>(std::min<std::size_t>(clip.features.size(), INT_MAX)))];
    ++stored;
  }
  for (int g = 0; g < kGroups; ++g) {
    Group& group = groups_[g];
    const std::size_t total = group.ids.size() + lanes[g];
    group.ids.reserve(total);
    group.clips.reserve(total);
    group.blocks.reserve((total + kLanes - 1) / kLanes);
    group.feature_profiles.reserve(group.blocks.capacity());
    group.symbol_profiles.reserve(group.blocks.capacity());
  }
  where_.reserve(where_.size() + stored);
}

template <typename EachBlock>
void SegmentSummaries::VisitEveryBlock(WorkerPool& pool, int threads,
                                       const EachBlock& each_block) const {
  struct Take {
    int group;
    std::size_t first_block, end_block;
  };
  std::vector<Take> takes;
  for (int g = 0; g < kGroups; ++g) {
    const std::size_t blocks = groups_[g].blocks.size();
    for (std::size_t b = 0; b < blocks; b += kBlocksPerTake) {
      takes.push_back({g, b, std::min(b + kBlocksPerTake, blocks)});
    }
  }
  std::atomic<std::size_t> next{0};
  const int parts = static_cast<int>(std::min<std::size_t>(std::max(1, threads), takes.size()));
  pool.Run(parts, [&](int part) {
    for (std::size_t t = next++; t < takes.size(); t = next++) {
      for (std::size_t b = takes[t].first_block; b < takes[t].end_block; ++b) {
        each_block(part, takes[t].group, b);
      }
    }
  });
}

template <typename BlockBounds>
void SegmentSummaries::BoundEveryBlock(std::vector<ScreenedClip>& out, WorkerPool& pool,
                                       int threads, const BlockBounds& block_bounds) const {
  std::array<std::size_t, kGroups> group_at;  // where each group's first lane goes in `out`
  std::size_t at = out.size();
  for (int g = 0; g < kGroups; ++g) {
    group_at[g] = at;
    at += groups_[g].ids.size();
  }
  out.resize(at);
  VisitEveryBlock(pool, threads, [&](int part, int g, std::size_t b) {
    const Group& group = groups_[g];
    float bounds[kLanes];
    block_bounds(part, g, b, bounds);
    const std::size_t first = b * kLanes;
    const std::size_t lanes = std::min<std::size_t>(kLanes, group.ids.size() - first);
    ScreenedClip* to = out.data() + group_at[g] + first;
    for (std::size_t l = 0; l < lanes; ++l) {
      to[l] = {bounds[l], group.ids[first + l], group.clips[first + l]};
    }
  });
}

void SegmentSummaries::FeatureBounds(std::span<const FeaturePoint> query, double band_fraction,
                                     std::vector<ScreenedClip>& out, WorkerPool& pool, int threads,
                                     InstructionSet instruction_set) const {
  const int n = static_cast<int>(query.size());
  if (n == 0) return;
  int slice_rows[kSlices] = {};
  float slice_lo[kSlices][3], slice_hi[kSlices][3];
  for (int r = 0; r < kSlices; ++r) {
    for (int d = 0; d < 3; ++d) {
      slice_lo[r][d] = kEmptyLo;
      slice_hi[r][d] = kEmptyHi;
    }
  }
  for (int i = 0; i < n; ++i) {
    const int r = SliceOf(i, n);
    ++slice_rows[r];
    for (int d = 0; d < 3; ++d) {
      slice_lo[r][d] = std::min(slice_lo[r][d], query[i][d]);
      slice_hi[r][d] = std::max(slice_hi[r][d], query[i][d]);
    }
  }
  int slice_of_term[kSlices];
  for (int r = 0, t = 0; r < kSlices; ++r) {
    if (slice_rows[r] > 0) slice_of_term[t++] = r;
  }
  const RangeBoxes query_boxes(query);
  auto group_terms = std::make_unique<std::array<QueryTerms, kGroups>>();
  for (int g = 0; g < kGroups; ++g) {
    if (groups_[g].ids.empty()) continue;
    QueryTerms& terms = (*group_terms)[g];
    MakeSliceTerms(slice_rows, n, kGroupLength[g], band_fraction, terms.slices);
    terms.slice_lo = slice_lo;
    terms.slice_hi = slice_hi;
    terms.slice_of_term = slice_of_term;
    terms.length = static_cast<float>(n);
    const double reach = Reach(n, kGroupLength[g], band_fraction);
    for (int s = 0; s < kSegments; ++s) {
      int first = 0, last = n - 1;
      if (std::isfinite(reach)) {
        first = std::clamp(static_cast<int>(std::ceil((double(s) / kSegments - reach) * (n - 1))),
                           0, n - 1);
        last = std::clamp(
            static_cast<int>(std::floor((double(s + 1) / kSegments + reach) * (n - 1))), 0, n - 1);
      }
      const Box box = query_boxes.Of(first, last);
      for (int d = 0; d < 3; ++d) {
        terms.envelope_lo[s][d] = box.lo[d];
        terms.envelope_hi[s][d] = box.hi[d];
      }
    }
  }
  std::vector<std::unique_ptr<BlockTable>> tables(std::max(1, threads));
  // Scratch: every entry a pass reads is written first, but the empty one, written here.
  for (auto& table : tables) {
    table = std::make_unique_for_overwrite<BlockTable>();
    for (int d = 0; d < 3; ++d) {
      std::fill_n(table->lo[kEmptyEntry][d], kLanes, kEmptyLo);
      std::fill_n(table->hi[kEmptyEntry][d], kLanes, kEmptyHi);
    }
  }
  const BlockFeatureBoundsKernel block_bounds =
      KernelFor(instruction_set, BlockFeatureBoundsBaseline, BlockFeatureBoundsAvx2,
                BlockFeatureBoundsAvx512);
  BoundEveryBlock(out, pool, threads, [&](int part, int g, std::size_t b, float* bounds) {
    const Block& block = groups_[g].blocks[b];
    block_bounds(block.lo, block.hi, block.count, block.length, (*group_terms)[g], *tables[part],
                 bounds);
  });
}

void SegmentSummaries::SymbolBounds(std::span<const Symbol> query, double band_fraction,
                                    std::vector<ScreenedClip>& out, WorkerPool& pool,
                                    int threads) const {
  const int n = static_cast<int>(query.size());
  if (n == 0) return;
  int slice_rows[kSlices] = {};
  std::uint8_t slice_bits[kSlices] = {};
  for (int i = 0; i < n; ++i) {
    const int r = SliceOf(i, n);
    ++slice_rows[r];
    slice_bits[r] |= SymbolBits(query[i]);
  }
  int slice_of_term[kSlices];
  for (int r = 0, t = 0; r < kSlices; ++r) {
    if (slice_rows[r] > 0) slice_of_term[t++] = r;
  }
  // Body parts whose two bits are both clear in the given bits.
  std::uint8_t disjoint_parts[64];
  for (int bits = 0; bits < 64; ++bits) {
    disjoint_parts[bits] = ((bits & 3) == 0) + ((bits & 12) == 0) + ((bits & 48) == 0);
  }
  auto group_terms = std::make_unique<std::array<SliceTerms, kGroups>>();
  for (int g = 0; g < kGroups; ++g) {
    if (groups_[g].ids.empty()) continue;
    MakeSliceTerms(slice_rows, n, kGroupLength[g], band_fraction, (*group_terms)[g]);
  }
  BoundEveryBlock(out, pool, threads, [&](int, int g, std::size_t b, float* bounds) {
    const Block& block = groups_[g].blocks[b];
    const SliceTerms& terms = (*group_terms)[g];
    // The entries of kEntries, as symbol bits; the runs below write all but the empty one.
    std::uint8_t table[kEntries][kLanes];
    std::fill_n(table[kEmptyEntry], kLanes, 0);
    for (int start = 0; start < kSegments; start += terms.run) {
      const int end = std::min(kSegments, start + terms.run);
      for (int s = start; s < end; ++s) {
        for (int l = 0; l < kLanes; ++l) {
          table[kSegments + s][l] =
              (s == start ? 0 : table[kSegments + s - 1][l]) | block.symbols[s][l];
        }
      }
      for (int s = end - 1; s >= start; --s) {
        for (int l = 0; l < kLanes; ++l) {
          table[s][l] = (s == end - 1 ? 0 : table[s + 1][l]) | block.symbols[s][l];
        }
      }
    }
    for (int l = 0; l < kLanes; ++l) {
      float total = 0;
      for (int t = 0; t < terms.count; ++t) {
        const SliceTerm& term = terms.terms[t];
        const std::uint8_t present = table[term.entries[0]][l] | table[term.entries[1]][l];
        total += term.rows * disjoint_parts[present & slice_bits[slice_of_term[t]]];
      }
      bounds[l] = total / (n + block.length[l]);
    }
  });
}

template <bool kEuclidean>
void SegmentSummaries::NearestByProfile(const Profile& query, ProfileBlocks Group::*profiles,
                                        std::size_t count,
                                        const std::function<bool(const ScreenedClip&)>& admit,
                                        WorkerPool& pool, int threads,
                                        std::vector<ScreenedClip>& out) const {
  if (count == 0) return;
  const auto block_distances =
      KernelFor(FastestInstructionSet(), BlockProfileDistancesBaseline<kEuclidean>,
                BlockProfileDistancesAvx2<kEuclidean>, BlockProfileDistancesAvx512<kEuclidean>);
  // Per thread, a max-heap of the nearest so far: most clips are turned away by one comparison.
  std::vector<std::vector<ScreenedClip>> nearest(std::max(1, threads));
  for (auto& heap : nearest) heap.reserve(count + 1);
  VisitEveryBlock(pool, threads, [&](int part, int g, std::size_t b) {
    const Group& group = groups_[g];
    std::vector<ScreenedClip>& heap = nearest[part];
    float distances[kLanes];
    block_distances((group.*profiles)[b].mean, query, distances);
    const std::size_t first = b * kLanes;
    const std::size_t lanes = std::min<std::size_t>(kLanes, group.ids.size() - first);
    for (std::size_t l = 0; l < lanes; ++l) {
      if (heap.size() == count && distances[l] > heap.front().bound) continue;
      const ScreenedClip clip{distances[l], group.ids[first + l], group.clips[first + l]};
      if (heap.size() == count && !ScreenedBefore(clip, heap.front())) continue;
      if (!admit(clip)) continue;
      heap.push_back(clip);
      std::push_heap(heap.begin(), heap.end(), ScreenedBefore);
      if (heap.size() > count) {
        std::pop_heap(heap.begin(), heap.end(), ScreenedBefore);
        heap.pop_back();
      }
    }
  });
  for (const auto& heap : nearest) out.insert(out.end(), heap.begin(), heap.end());
  const std::size_t kept = std::min(count, out.size());
  std::partial_sort(out.begin(), out.begin() + kept, out.end(), ScreenedBefore);
  out.resize(kept);
}

void SegmentSummaries::NearestByFeatureProfile(
    std::span<const FeaturePoint> query, std::size_t count,
    const std::function<bool(const ScreenedClip&)>& admit, WorkerPool& pool, int threads,
    std::vector<ScreenedClip>& out) const {
  out.clear();
  if (query.empty()) return;
  NearestByProfile<true>(ProfileOf(query, FeatureCoordinate), &Group::feature_profiles, count,
                         admit, pool, threads, out);
}

void SegmentSummaries::NearestBySymbolProfile(std::span<const Symbol> query, std::size_t count,
                                              const std::function<bool(const ScreenedClip&)>& admit,
                                              WorkerPool& pool, int threads,
                                              std::vector<ScreenedClip>& out) const {
  out.clear();
  if (query.empty()) return;
  NearestByProfile<false>(ProfileOf(query, SymbolCoordinate), &Group::symbol_profiles, count, admit,
                          pool, threads, out);
}

}  // namespace motionq::search::internal
