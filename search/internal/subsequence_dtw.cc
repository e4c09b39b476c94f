#include "search/internal/subsequence_dtw.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <tuple>
#include <type_traits>

#include "core/internal/semantic_cube.h"

namespace motionq::search::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The nearest-point bound is a float sum: it prunes only when above the threshold by this much
// (its rounding is far below).
constexpr double kFloatMargin = 1e-4;
// Windows per block of the nearest-point bounds.
constexpr int kBlockWindows = 32;

bool Prunes(double bound, double margin, double threshold) {
  return bound * (1 - margin) > threshold * (1 + margin);
}

// The local costs are computed as core/dtw.cc computes them, so that distances agree to the
// bit: for features in ClipMatcher::FillCosts, for symbols here.
float LocalCost(Symbol a, Symbol b) {
  return static_cast<float>(motionq::internal::SymbolPartDistance(a, b));
}

// What each block of kBlockWindows consecutive clip windows holds, coarsely: the bounding box of
// its features (coordinate-major, for vector code), or the symbols present. A point's distance
// to a block is at most its local cost to any window of the block.
struct FeatureBlocks {
  std::vector<float> lo[3], hi[3];
};
struct SymbolBlocks {
  std::vector<std::uint8_t> present;  // bit s: symbol s occurs
};

void Summarise(std::span<const FeaturePoint> clip, FeatureBlocks& blocks) {
  const std::size_t count = (clip.size() + kBlockWindows - 1) / kBlockWindows;
  for (int d = 0; d < 3; ++d) {
    blocks.lo[d].assign(count, std::numeric_limits<float>::infinity());
    blocks.hi[d].assign(count, -std::numeric_limits<float>::infinity());
  }
  for (std::size_t j = 0; j < clip.size(); ++j) {
    const std::size_t b = j / kBlockWindows;
    for (int d = 0; d < 3; ++d) {
      blocks.lo[d][b] = std::min(blocks.lo[d][b], clip[j][d]);
      blocks.hi[d][b] = std::max(blocks.hi[d][b], clip[j][d]);
    }
  }
}
void Summarise(std::span<const Symbol> clip, SymbolBlocks& blocks) {
  blocks.present.assign((clip.size() + kBlockWindows - 1) / kBlockWindows, 0);
  for (std::size_t j = 0; j < clip.size(); ++j) {
    blocks.present[j / kBlockWindows] |= 1u << static_cast<int>(clip[j]);
  }
}

// The query coordinate-major, so that the loops over its windows run on vectors.
struct QueryColumns {
  std::vector<float> x[3];
};
QueryColumns ColumnsOf(std::span<const FeaturePoint> query) {
  QueryColumns columns;
  for (int d = 0; d < 3; ++d) {
    columns.x[d].resize(query.size());
    for (std::size_t i = 0; i < query.size(); ++i) columns.x[d][i] = query[i][d];
  }
  return columns;
}
QueryColumns ColumnsOf(std::span<const Symbol>) { return {}; }

void DistancesTo(const FeatureBlocks& blocks, std::size_t b, std::span<const FeaturePoint>,
                 const QueryColumns& columns, float* __restrict out) {
  const float lo0 = blocks.lo[0][b], lo1 = blocks.lo[1][b], lo2 = blocks.lo[2][b];
  const float hi0 = blocks.hi[0][b], hi1 = blocks.hi[1][b], hi2 = blocks.hi[2][b];
  const float* __restrict q0 = columns.x[0].data();
  const float* __restrict q1 = columns.x[1].data();
  const float* __restrict q2 = columns.x[2].data();
  const std::size_t n = columns.x[0].size();
  for (std::size_t i = 0; i < n; ++i) {
    const float o0 = std::max(std::max(lo0 - q0[i], q0[i] - hi0), 0.0f);
    const float o1 = std::max(std::max(lo1 - q1[i], q1[i] - hi1), 0.0f);
    const float o2 = std::max(std::max(lo2 - q2[i], q2[i] - hi2), 0.0f);
    out[i] = std::sqrt(o0 * o0 + o1 * o1 + o2 * o2);
  }
}
void DistancesTo(const SymbolBlocks& blocks, std::size_t b, std::span<const Symbol> query,
                 const QueryColumns&, float* out) {
  for (std::size_t i = 0; i < query.size(); ++i) {
    float nearest = std::numeric_limits<float>::infinity();
    for (int s = 0; s < kSymbolCount; ++s) {
      if (blocks.present[b] >> s & 1) {
        nearest = std::min(nearest, LocalCost(query[i], static_cast<Symbol>(s)));
      }
    }
    out[i] = nearest;
  }
}

template <typename Point>
using BlocksOf = std::conditional_t<std::is_same_v<Point, Symbol>, SymbolBlocks, FeatureBlocks>;

// Appends to `distances`, block-major, every query window's distance to each block of `clip`:
// distances[start + b * n + i] for block b and query window i. Returns the number of blocks.
template <typename Point>
int BlockDistances(std::span<const Point> query, const QueryColumns& columns,
                   std::span<const Point> clip, BlocksOf<Point>& summaries,
                   std::vector<float>& distances) {
  Summarise(clip, summaries);
  const std::size_t blocks = (clip.size() + kBlockWindows - 1) / kBlockWindows;
  const std::size_t start = distances.size();
  distances.resize(start + blocks * query.size());
  for (std::size_t b = 0; b < blocks; ++b) {
    DistancesTo(summaries, b, query, columns, distances.data() + start + b * query.size());
  }
  return static_cast<int>(blocks);
}

// Sum over query windows of the distance to the nearest block of blocks [first, last]: at most
// the cost of any alignment of the query with windows of those blocks. `nearest` is scratch.
double NearestBlockCost(std::span<const float> distances, int n, int first, int last,
                        std::vector<float>& nearest) {
  const float* row = distances.data() + static_cast<std::size_t>(first) * n;
  nearest.assign(row, row + n);
  for (int b = first + 1; b <= last; ++b) {
    row = distances.data() + static_cast<std::size_t>(b) * n;
    for (int i = 0; i < n; ++i) nearest[i] = std::min(nearest[i], row[i]);
  }
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += nearest[i];
  return sum;
}

template <typename Point>
std::span<const Point> SequenceOf(const IndexedClipInfo& clip);
template <>
std::span<const FeaturePoint> SequenceOf(const IndexedClipInfo& clip) {
  return clip.features;
}
template <>
std::span<const Symbol> SequenceOf(const IndexedClipInfo& clip) {
  return clip.symbols;
}

bool MatchBefore(const SegmentMatch& a, const SegmentMatch& b) {
  return std::tie(a.distance, a.clip->clip_id, a.first_window) <
         std::tie(b.distance, b.clip->clip_id, b.first_window);
}

// The k best matches so far over the database.
class TopMatches {
 public:
  TopMatches(int k, double max_distance) : k_(k), max_distance_(max_distance) {}

  // Matches above it cannot enter.
  double threshold() const {
    if (static_cast<int>(best_.size()) < k_) return max_distance_;
    return std::min(max_distance_, best_.back().distance);
  }

  void Offer(SegmentMatch match) {
    if (match.distance > max_distance_) return;
    if (static_cast<int>(best_.size()) == k_ && !MatchBefore(match, best_.back())) return;
    best_.insert(std::upper_bound(best_.begin(), best_.end(), match, MatchBefore),
                 std::move(match));
    if (static_cast<int>(best_.size()) > k_) best_.pop_back();
  }

  std::vector<SegmentMatch> Take() { return std::move(best_); }

 private:
  const int k_;
  const double max_distance_;
  std::vector<SegmentMatch> best_;  // sorted by MatchBefore
};

// A start's best match: (distance, first, last), ordered as the greedy choice orders them.
using Candidate = std::tuple<double, int, int>;

// One clip at a time; the buffers are reused.
template <typename Point>
class ClipMatcher {
 public:
  ClipMatcher(std::span<const Point> query, const SubsequenceBand& band, Pruning pruning,
              SegmentSearchStats& stats)
      : query_(query),
        n_(static_cast<int>(query.size())),
        band_(band),
        pruning_(pruning),
        stats_(stats) {}

  // Offers the clip's greedy matches that can enter `top`.
  // `block_distances`: BlockDistances of the clip (unused when exhaustive).
  void Match(const std::shared_ptr<const IndexedClipInfo>& clip,
             std::span<const float> block_distances, TopMatches& top) {
    clip_ = SequenceOf<Point>(*clip);
    m_ = static_cast<int>(clip_.size());
    if (m_ < band_.min_length) return;
    const int starts = m_ - band_.min_length + 1;
    stats_.starts += starts;
    stats_.exhaustive_cells += ExhaustiveCells();
    costs_.resize(static_cast<std::size_t>(n_) * m_);
    to_go_.resize(static_cast<std::size_t>(n_) * (m_ + 1));
    const double threshold = top.threshold();
    const bool bounded = pruning_ == Pruning::kBounds && threshold < kInfinity;
    pass_threshold_ = bounded ? threshold : kInfinity;
    pass_slack_ = 1e-9 * threshold * (2.0 * n_ + 3.0 * band_.max_length);

    // Blocks of starts whose matches cannot reach the k best are skipped whole: no costs, no
    // pass. A match from block b lies within blocks b..b + reach.
    const int blocks = (starts + kBlockWindows - 1) / kBlockWindows;
    open_.assign(blocks, true);
    if (bounded) {
      const int clip_blocks = (m_ + kBlockWindows - 1) / kBlockWindows;
      const int reach = (kBlockWindows + band_.max_length - 2) / kBlockWindows;
      for (int b = 0; b < blocks; ++b) {
        const double cost = NearestBlockCost(block_distances, n_, b,
                                             std::min(clip_blocks - 1, b + reach), nearest_);
        if (Prunes(cost / (n_ + band_.max_length), kFloatMargin, threshold)) {
          open_[b] = false;
          stats_.starts_pruned += std::min(starts, (b + 1) * kBlockWindows) - b * kBlockWindows;
        }
      }
    }

    std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> heap;
    for (int b = 0; b < blocks;) {
      if (!open_[b]) {
        ++b;
        continue;
      }
      int e = b;
      while (e + 1 < blocks && open_[e + 1]) ++e;
      // Starts of blocks b..e and every window their matches may use.
      const int first_start = b * kBlockWindows;
      const int last_start = std::min(starts, (e + 1) * kBlockWindows) - 1;
      const int column_end = std::min(m_, last_start + band_.max_length);
      FillCosts(first_start, column_end);
      if (bounded) ReversePass(first_start, column_end);
      for (int first = first_start; first <= last_start; ++first) {
        if (bounded && PassPrunes(ToGo(0)[first])) {
          ++stats_.starts_pruned;
          continue;
        }
        const Candidate best = Follow(first, m_ - 1, top.threshold());
        if (std::get<0>(best) < kInfinity) heap.push(best);
      }
      b = e + 1;
    }

    std::map<int, int> chosen;  // first -> last window of the matches taken
    int taken = 0;
    while (!heap.empty() && taken < matches_per_clip_) {
      const auto [distance, first, last] = heap.top();
      heap.pop();
      if (distance > top.threshold()) break;
      auto next = chosen.upper_bound(first);
      if (next != chosen.begin() && std::prev(next)->second >= first) continue;
      if (next != chosen.end() && last >= next->first) {
        // Its best overlaps a match taken since: its best that ends before it.
        const Candidate best = Follow(first, next->first - 1, top.threshold());
        if (std::get<0>(best) < kInfinity) heap.push(best);
        continue;
      }
      chosen.emplace(first, last);
      ++taken;
      top.Offer({clip, first, last, distance});
    }
  }

  void set_matches_per_clip(int limit) { matches_per_clip_ = limit; }

 private:
  // Cells of following every start with nothing abandoned.
  std::int64_t ExhaustiveCells() const {
    const auto cells_from = [&](int first) {
      const int last_offset = std::min(band_.max_length, m_ - first) - 1;
      std::int64_t cells = 0;
      for (int i = 0; i < n_; ++i) {
        const int hi = std::min(band_.hi[i], last_offset);
        if (hi < band_.lo[i]) break;
        cells += hi - band_.lo[i] + 1;
      }
      return cells;
    };
    // Starts at least the longest match away from the clip's end all use the whole band.
    const int whole_band = std::max(0, m_ - band_.max_length + 1);
    std::int64_t cells = whole_band > 0 ? whole_band * cells_from(0) : 0;
    for (int first = whole_band; first + band_.min_length <= m_; ++first) {
      cells += cells_from(first);
    }
    return cells;
  }

  // Local costs of every query window against clip windows [first, end).
  void FillCosts(int first, int end) {
    if constexpr (std::is_same_v<Point, FeaturePoint>) {
      // Coordinate-major, so that the loop below runs on vectors.
      for (int d = 0; d < 3; ++d) columns_[d].resize(m_);
      for (int j = first; j < end; ++j) {
        for (int d = 0; d < 3; ++d) columns_[d][j] = clip_[j][d];
      }
      const float* __restrict x0 = columns_[0].data();
      const float* __restrict x1 = columns_[1].data();
      const float* __restrict x2 = columns_[2].data();
      for (int i = 0; i < n_; ++i) {
        float* __restrict row = costs_.data() + static_cast<std::size_t>(i) * m_;
        const float a0 = query_[i][0], a1 = query_[i][1], a2 = query_[i][2];
        for (int j = first; j < end; ++j) {
          const float d0 = a0 - x0[j], d1 = a1 - x1[j], d2 = a2 - x2[j];
          row[j] = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
        }
      }
    } else {
      for (int i = 0; i < n_; ++i) {
        float* row = costs_.data() + static_cast<std::size_t>(i) * m_;
        for (int j = first; j < end; ++j) row[j] = LocalCost(query_[i], clip_[j]);
      }
    }
  }
  float Cost(int i, int j) const { return costs_[static_cast<std::size_t>(i) * m_ + j]; }

  // The reverse pass over clip windows [first, end), as in the header: to_go_[i][j] is the
  // least sum, over any alignment of query windows i.. with clip windows j..end-1 that ends
  // anywhere, of its costs minus pass_threshold_ per column it advances. No band, no length
  // bound: a match from j (inside the range) at distance <= pass_threshold_ needs to_go_[0][j]
  // <= pass_threshold_ (n + 1).
  void ReversePass(int first, int end) {
    const std::size_t stride = static_cast<std::size_t>(m_) + 1;
    const double step = pass_threshold_;
    double* last = to_go_.data() + (n_ - 1) * stride;
    last[end] = kInfinity;
    double right = kInfinity;
    for (int j = end - 1; j >= first; --j) {
      right = Cost(n_ - 1, j) + std::min(0.0, right - step);
      last[j] = right;
    }
    // Each row's cells form one chain of dependent operations from right to left; kWave rows run
    // together, row i - r lagging r columns behind row i, so that their chains overlap.
    constexpr int kWave = 8;
    for (int top = n_ - 2; top >= 0; top -= kWave) {
      const int rows = std::min(kWave, top + 1);
      double right_of[kWave];
      for (int r = 0; r < rows; ++r) {
        to_go_[(top - r) * stride + end] = kInfinity;
        right_of[r] = kInfinity;
      }
      for (int t = end - 1; t >= first - (rows - 1); --t) {
        for (int r = 0; r < rows; ++r) {
          const int j = t + r;
          if (j < first || j >= end) continue;
          const int i = top - r;
          const double* below = to_go_.data() + (i + 1) * stride;
          right_of[r] = Cost(i, j) + std::min({below[j], below[j + 1] - step, right_of[r] - step});
          to_go_[i * stride + j] = right_of[r];
        }
      }
    }
  }
  bool PassPrunes(double value) const { return value > pass_threshold_ * (n_ + 1) + pass_slack_; }
  const double* ToGo(int i) const {
    return to_go_.data() + static_cast<std::size_t>(i) * (static_cast<std::size_t>(m_) + 1);
  }

  // The best match from window `first` ending at or before `last_window`, or +infinity when
  // none is at or below `threshold` (abandoned as soon as none can be, unless exhaustive).
  Candidate Follow(int first, int last_window, double threshold) {
    const int longest = std::min(band_.max_length, last_window - first + 1);
    const Candidate none{kInfinity, first, first};
    if (longest < band_.min_length) return none;
    const int width = longest;
    const double abandon_scale = n_ + longest;
    const double abandon = pruning_ == Pruning::kBounds ? threshold : kInfinity;
    previous_.assign(width + 1, kInfinity);
    current_.assign(width + 1, kInfinity);
    const int* lo = band_.lo.data();
    const int* hi = band_.hi.data();
    // Row buffers hold offset j at index j + 1; index 0 stays +infinity.
    int previous_lo = 0, previous_hi = std::min(hi[0], width - 1);
    double sum = 0;
    for (int j = 0; j <= previous_hi; ++j) previous_[j + 1] = sum += Cost(0, first + j);
    stats_.cells += previous_hi + 1;
    if (previous_[1] / abandon_scale > abandon) return none;
    int stale_lo = 0, stale_hi = -1;
    for (int i = 1; i < n_; ++i) {
      std::fill(current_.begin() + stale_lo + 1, current_.begin() + stale_hi + 2, kInfinity);
      const int row_lo = lo[i], row_hi = std::min(hi[i], width - 1);
      if (row_lo > row_hi) return none;
      double left = kInfinity, row_min = kInfinity;
      for (int j = row_lo; j <= row_hi; ++j) {
        left = std::min({previous_[j + 1], previous_[j], left}) + Cost(i, first + j);
        current_[j + 1] = left;
        row_min = std::min(row_min, left);
      }
      stats_.cells += row_hi - row_lo + 1;
      if (row_min / abandon_scale > abandon) return none;
      if (pass_threshold_ < kInfinity && i + 1 < n_ && Unreachable(i, first, row_lo, row_hi)) {
        return none;
      }
      std::swap(previous_, current_);
      stale_lo = previous_lo;
      stale_hi = previous_hi;
      previous_lo = row_lo;
      previous_hi = row_hi;
    }
    Candidate best = none;
    const int shortest = std::max(band_.min_length, lo[n_ - 1] + 1);
    for (int length = shortest; length <= previous_hi + 1; ++length) {
      const double distance = previous_[length] / (n_ + length);
      if (distance < std::get<0>(best)) best = {distance, first, first + length - 1};
    }
    if (std::get<0>(best) > threshold) return none;
    return best;
  }

  // Whether no cell of row i (offsets row_lo..row_hi of `current_`) can complete to a match at
  // or below the pass's threshold, by the pass's cost to go.
  bool Unreachable(int i, int first, int row_lo, int row_hi) const {
    const double* below = ToGo(i + 1) + first;
    const double step = pass_threshold_;
    double best = kInfinity;
    for (int j = row_lo; j <= row_hi; ++j) {
      const double through = current_[j + 1] - step * j + std::min(below[j], below[j + 1] - step);
      best = std::min(best, through);
    }
    return PassPrunes(best);
  }

  const std::span<const Point> query_;
  const int n_;
  const SubsequenceBand& band_;
  const Pruning pruning_;
  SegmentSearchStats& stats_;
  int matches_per_clip_ = kDefaultMatchesPerClip;
  std::span<const Point> clip_;
  int m_ = 0;
  std::vector<float> columns_[3];      // the clip's features, coordinate-major
  std::vector<float> costs_;           // [query window][clip window]
  std::vector<bool> open_;             // per block of starts: not skipped
  std::vector<double> to_go_;          // the reverse pass: [query window][clip window 0..m_]
  double pass_threshold_ = kInfinity;  // +infinity: no pass for this clip
  double pass_slack_ = 0;
  std::vector<double> previous_, current_;
  std::vector<float> nearest_;  // NearestBlockCost's scratch
};

template <typename Point>
std::vector<SegmentMatch> Search(std::span<const Point> query,
                                 std::span<const std::shared_ptr<const IndexedClipInfo>> clips,
                                 const SegmentSearchOptions& options, Pruning pruning,
                                 SegmentSearchStats& stats) {
  const int n = static_cast<int>(query.size());
  const SubsequenceBand band = MakeSubsequenceBand(n, options.min_length_ratio,
                                                   options.max_length_ratio, options.band_fraction);
  // (bound, index into clips): visited from the lowest bound up.
  std::vector<std::pair<double, std::size_t>> order;
  // Clip c's BlockDistances are block_distances[offset[c], offset[c + 1]).
  std::vector<float> block_distances;
  std::vector<std::size_t> offset(clips.size() + 1, 0);
  const QueryColumns columns = ColumnsOf(query);
  BlocksOf<Point> summaries;
  std::vector<float> nearest;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    offset[c] = block_distances.size();
    const IndexedClipInfo& clip = *clips[c];
    const std::span<const Point> sequence = SequenceOf<Point>(clip);
    if (sequence.empty() || !options.filter.Matches(clip)) continue;
    if (options.clip_id && clip.clip_id != *options.clip_id) continue;
    ++stats.clips;
    double bound = 0;
    if (pruning == Pruning::kBounds) {
      const int longest = std::min<int>(band.max_length, static_cast<int>(sequence.size()));
      const int blocks = BlockDistances(query, columns, sequence, summaries, block_distances);
      bound = NearestBlockCost(std::span<const float>(block_distances).subspan(offset[c]), n, 0,
                               blocks - 1, nearest) /
              (n + longest);
    }
    order.emplace_back(bound, c);
  }
  offset[clips.size()] = block_distances.size();
  std::sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    return a.first < b.first ||
           (a.first == b.first && clips[a.second]->clip_id < clips[b.second]->clip_id);
  });
  TopMatches top(options.k, options.max_distance);
  ClipMatcher<Point> matcher(query, band, pruning, stats);
  matcher.set_matches_per_clip(options.matches_per_clip);
  for (std::size_t at = 0; at < order.size(); ++at) {
    if (Prunes(order[at].first, kFloatMargin, top.threshold())) {
      stats.clips_pruned += static_cast<std::int64_t>(order.size() - at);
      break;
    }
    const std::size_t c = order[at].second;
    matcher.Match(
        clips[c],
        std::span<const float>(block_distances).subspan(offset[c], offset[c + 1] - offset[c]), top);
  }
  return top.Take();
}

}  // namespace

SubsequenceBand MakeSubsequenceBand(int query_length, double min_length_ratio,
                                    double max_length_ratio, double band_fraction) {
  SubsequenceBand band;
  const int n = query_length;
  band.min_length = std::max(1, static_cast<int>(std::ceil(min_length_ratio * n)));
  band.max_length = std::max(band.min_length, static_cast<int>(std::floor(max_length_ratio * n)));
  band.lo.assign(n, 0);
  band.hi.assign(n, band.max_length - 1);
  if (band_fraction >= 1) return band;
  const double slack = band_fraction * n;
  for (int i = 0; i < n; ++i) {
    band.lo[i] = std::clamp(static_cast<int>(std::ceil(min_length_ratio * (i - slack))), 0, i);
    band.hi[i] = std::clamp(static_cast<int>(std::floor(max_length_ratio * (i + slack))),
                            std::min(i, band.max_length - 1), band.max_length - 1);
  }
  return band;
}

std::vector<SegmentMatch> SearchSegments(
    const SearchQuery& query, std::span<const std::shared_ptr<const IndexedClipInfo>> clips,
    const SegmentSearchOptions& options, Pruning pruning, SegmentSearchStats* stats) {
  SegmentSearchStats local;
  SegmentSearchStats& counts = stats ? *stats : local;
  if (options.sequence == SegmentSequence::kSymbols) {
    return Search<Symbol>(query.symbols, clips, options, pruning, counts);
  }
  return Search<FeaturePoint>(query.features, clips, options, pruning, counts);
}

}  // namespace motionq::search::internal
