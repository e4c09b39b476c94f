#include "search/internal/subsequence_dtw.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <tuple>

#include "core/internal/semantic_cube.h"

namespace motionq::search::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The nearest-point bound is a float sum: it prunes only when above the threshold by this much
// (its rounding is far below).
constexpr double kFloatMargin = 1e-4;
// The reverse pass adds the same costs as a match's DTW in another order.
constexpr double kSumMargin = 1e-9;
// Windows per box of the nearest-point bound.
constexpr int kBoxWindows = 32;

bool Prunes(double bound, double margin, double threshold) {
  return bound * (1 - margin) > threshold * (1 + margin);
}

// The local costs, computed as core/dtw.cc computes them, so that distances agree to the bit.
float LocalCost(const FeaturePoint& a, const FeaturePoint& b) {
  const float d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}
float LocalCost(Symbol a, Symbol b) {
  return static_cast<float>(motionq::internal::SymbolPartDistance(a, b));
}

// Lower bound of sum over query windows of the distance to the nearest window of `clip`.
double NearestPointCost(std::span<const FeaturePoint> query, std::span<const FeaturePoint> clip) {
  std::vector<FeaturePoint> lo, hi;
  for (std::size_t first = 0; first < clip.size(); first += kBoxWindows) {
    FeaturePoint box_lo = clip[first], box_hi = clip[first];
    const std::size_t last = std::min(clip.size(), first + kBoxWindows);
    for (std::size_t j = first + 1; j < last; ++j) {
      for (int d = 0; d < 3; ++d) {
        box_lo[d] = std::min(box_lo[d], clip[j][d]);
        box_hi[d] = std::max(box_hi[d], clip[j][d]);
      }
    }
    lo.push_back(box_lo);
    hi.push_back(box_hi);
  }
  double sum = 0;
  for (const FeaturePoint& point : query) {
    float nearest = std::numeric_limits<float>::infinity();
    for (std::size_t b = 0; b < lo.size(); ++b) {
      float squared = 0;
      for (int d = 0; d < 3; ++d) {
        const float outside = std::max({lo[b][d] - point[d], point[d] - hi[b][d], 0.0f});
        squared += outside * outside;
      }
      nearest = std::min(nearest, squared);
    }
    sum += std::sqrt(nearest);
  }
  return sum;
}

double NearestPointCost(std::span<const Symbol> query, std::span<const Symbol> clip) {
  bool present[kSymbolCount] = {};
  for (Symbol symbol : clip) present[static_cast<int>(symbol)] = true;
  double sum = 0;
  for (Symbol symbol : query) {
    float nearest = std::numeric_limits<float>::infinity();
    for (int s = 0; s < kSymbolCount; ++s) {
      if (present[s]) nearest = std::min(nearest, LocalCost(symbol, static_cast<Symbol>(s)));
    }
    sum += nearest;
  }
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
  void Match(const std::shared_ptr<const IndexedClipInfo>& clip, TopMatches& top) {
    clip_ = SequenceOf<Point>(*clip);
    m_ = static_cast<int>(clip_.size());
    if (m_ < band_.min_length) return;
    const int starts = m_ - band_.min_length + 1;
    stats_.starts += starts;
    stats_.exhaustive_cells += ExhaustiveCells();
    FillCosts();
    if (pruning_ == Pruning::kBounds) ReversePass();

    std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> heap;
    for (int first = 0; first < starts; ++first) {
      if (pruning_ == Pruning::kBounds) {
        const int longest = std::min(band_.max_length, m_ - first);
        if (Prunes(reverse_[first] / (n_ + longest), kSumMargin, top.threshold())) {
          ++stats_.starts_pruned;
          continue;
        }
      }
      const Candidate best = Follow(first, m_ - 1, top.threshold());
      if (std::get<0>(best) < kInfinity) heap.push(best);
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

  void FillCosts() {
    costs_.resize(static_cast<std::size_t>(n_) * m_);
    for (int i = 0; i < n_; ++i) {
      float* row = costs_.data() + static_cast<std::size_t>(i) * m_;
      const Point& point = query_[i];
      for (int j = 0; j < m_; ++j) row[j] = LocalCost(point, clip_[j]);
    }
  }
  float Cost(int i, int j) const { return costs_[static_cast<std::size_t>(i) * m_ + j]; }

  // reverse_[j]: the cheapest alignment of the whole query with any range starting at window
  // j, with no band and no length bound: a lower bound of the cost of every match from j.
  void ReversePass() {
    reverse_.assign(m_ + 1, kInfinity);
    below_.assign(m_ + 1, kInfinity);
    for (int j = 0; j < m_; ++j) below_[j] = Cost(n_ - 1, j);
    for (int i = n_ - 2; i >= 0; --i) {
      double right = kInfinity;
      for (int j = m_ - 1; j >= 0; --j) {
        right = Cost(i, j) + std::min({below_[j], below_[j + 1], right});
        reverse_[j] = right;
      }
      std::swap(reverse_, below_);
    }
    std::swap(reverse_, below_);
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

  const std::span<const Point> query_;
  const int n_;
  const SubsequenceBand& band_;
  const Pruning pruning_;
  SegmentSearchStats& stats_;
  int matches_per_clip_ = kDefaultMatchesPerClip;
  std::span<const Point> clip_;
  int m_ = 0;
  std::vector<float> costs_;             // [query window][clip window]
  std::vector<double> reverse_, below_;  // reverse pass rows, index m_ = +infinity
  std::vector<double> previous_, current_;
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
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const IndexedClipInfo& clip = *clips[c];
    const std::span<const Point> sequence = SequenceOf<Point>(clip);
    if (sequence.empty() || !options.filter.Matches(clip)) continue;
    ++stats.clips;
    double bound = 0;
    if (pruning == Pruning::kBounds) {
      const int longest = std::min<int>(band.max_length, static_cast<int>(sequence.size()));
      bound = NearestPointCost(query, sequence) / (n + longest);
    }
    order.emplace_back(bound, c);
  }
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
    matcher.Match(clips[order[at].second], top);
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
