#include "search/internal/exact_dtw_search.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include "core/dtw.h"
#include "search/internal/batch_dtw.h"

namespace motionq::search::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kSummaryMargin = 1e-4;
constexpr double kExactMargin = 1e-9;
// Clips a worker takes at a time: bounded and ranked by DTW together, in batches of similar
// lengths.
constexpr std::size_t kChunk = 16 * kBatchLanes;
constexpr std::size_t kLookahead = 8;

bool SummaryPrunes(float bound, double threshold) {
  return bound * (1 - kSummaryMargin) > threshold * (1 + kExactMargin);
}

// The k best (distance, id) so far, shared by the workers of one search.
class TopK {
 public:
  explicit TopK(int k) : k_(k) { best_.reserve(k + 1); }

  // The k-th best distance, +infinity until there are k.
  double threshold() const { return threshold_.load(std::memory_order_relaxed); }

  void Offer(std::int64_t id, double distance) {
    const Neighbor neighbor{id, distance};
    const auto before = [](const Neighbor& a, const Neighbor& b) {
      return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
    };
    std::lock_guard lock(mutex_);
    if (static_cast<int>(best_.size()) == k_ && !before(neighbor, best_.back())) return;
    best_.insert(std::upper_bound(best_.begin(), best_.end(), neighbor, before), neighbor);
    if (static_cast<int>(best_.size()) > k_) best_.pop_back();
    if (static_cast<int>(best_.size()) == k_) {
      threshold_.store(best_.back().distance, std::memory_order_relaxed);
    }
  }

  std::vector<Neighbor> Take() { return std::move(best_); }

 private:
  const int k_;
  std::mutex mutex_;
  std::vector<Neighbor> best_;  // sorted by (distance, id)
  std::atomic<double> threshold_{kInfinity};
};

// DtwBand of the query against each candidate length, computed once per length for all the
// workers of a search; the windows stay where they are for the cache's lifetime.
class BandCache {
 public:
  BandCache(int n, double band_fraction) : n_(n), band_fraction_(band_fraction) {}
  const BandWindows& For(int m) {
    std::lock_guard lock(mutex_);
    if (m >= static_cast<int>(by_length_.size())) by_length_.resize(m + 1);
    std::unique_ptr<BandWindows>& windows = by_length_[m];
    if (windows == nullptr) {
      windows = std::make_unique<BandWindows>();
      DtwBand(n_, m, band_fraction_, *windows);
    }
    return *windows;
  }

 private:
  const int n_;
  const double band_fraction_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<BandWindows>> by_length_;
};

// A worker's own view of the shared cache: the lengths it has met, without the lock.
class WorkerBands {
 public:
  explicit WorkerBands(BandCache& shared) : shared_(shared) {}
  const BandWindows& For(int m) {
    if (m >= static_cast<int>(known_.size())) known_.resize(m + 1, nullptr);
    if (known_[m] == nullptr) known_[m] = &shared_.For(m);
    return *known_[m];
  }

 private:
  BandCache& shared_;
  std::vector<const BandWindows*> known_;
};

template <typename Point>
class Cascade {
 public:
  Cascade(std::span<const Point> query, ScreenedBounds bounds, int k, double band_fraction,
          const std::function<std::span<const Point>(const ScreenedClip&)>& sequence_of,
          WorkerPool& pool, int threads)
      : query_(query),
        prune_(bounds == ScreenedBounds::kLowerBounds),
        sequence_of_(sequence_of),
        pool_(pool),
        top_(std::max(k, 1)),
        bands_(static_cast<int>(query.size()), band_fraction) {
    for (int t = 0; t < std::max(1, threads); ++t) {
      workers_.push_back(std::make_unique<Worker>(bands_));
    }
  }

  // Visits screened[first..last) in order of their bounds, on every worker; stops at the first
  // clip whose summary bound prunes it (the rest are no closer) and returns its index, or `last`.
  std::size_t Visit(const std::vector<ScreenedClip>& screened, std::size_t first,
                    std::size_t last) {
    next_ = first;
    stop_ = last;
    pool_.Run(static_cast<int>(workers_.size()), [&](int t) { Work(screened, *workers_[t]); });
    return std::min(stop_.load(), last);
  }

  double threshold() const { return top_.threshold(); }
  std::vector<Neighbor> Take() { return top_.Take(); }

  void AddStats(SearchStats& stats) const {
    stats.skipped += skipped_;
    stats.dropped_by_screen += dropped_by_screen_;
    stats.abandoned += abandoned_;
    stats.computed += computed_;
  }
  std::int64_t visited() const { return skipped_ + dropped_by_screen_ + abandoned_ + computed_; }

 private:
  struct Candidate {
    std::int64_t id;
    std::span<const Point> points;
    const BandWindows* windows;
  };
  struct Worker {
    explicit Worker(BandCache& shared) : bands(shared) {}
    WorkerBands bands;
    std::vector<Candidate> screened, kept;
  };

  // Batches of up to kBatchLanes of `candidates`, in order.
  template <typename Each>
  static void InBatches(const std::vector<Candidate>& candidates, const Each& each) {
    for (std::size_t first = 0; first < candidates.size(); first += kBatchLanes) {
      each(first, std::min<std::size_t>(kBatchLanes, candidates.size() - first));
    }
  }

  // candidates[first, first + count) with the current k-th distance as their limit.
  void FillBatch(const std::vector<Candidate>& candidates, std::size_t first, std::size_t count,
                 BatchCandidate<Point>* batch) const {
    const double threshold = top_.threshold();
    for (std::size_t c = 0; c < count; ++c) {
      const Candidate& candidate = candidates[first + c];
      const double cells = double(query_.size()) + double(candidate.points.size());
      batch[c] = {candidate.points, candidate.windows, threshold * (1 + kExactMargin) * cells};
    }
  }

  void Work(const std::vector<ScreenedClip>& screened, Worker& worker) {
    for (;;) {
      const std::size_t begin = next_.fetch_add(kChunk, std::memory_order_relaxed);
      const std::size_t end = std::min(begin + kChunk, stop_.load(std::memory_order_relaxed));
      if (begin >= end) return;
      worker.screened.clear();
      for (std::size_t at = begin; at < end; ++at) {
        // The entries a few clips ahead are fetched while this one is looked at.
        if (at + kLookahead < end && screened[at + kLookahead].clip != nullptr) {
          const IndexedClipInfo& ahead = *screened[at + kLookahead].clip;
          __builtin_prefetch(&ahead.features);
          __builtin_prefetch(&ahead.symbols);
        }
        const ScreenedClip& clip = screened[at];
        if (prune_ && SummaryPrunes(clip.bound, top_.threshold())) {
          StopAt(at);
          break;
        }
        const std::span<const Point> points = sequence_of_(clip);
        if (points.empty()) {
          ++skipped_;
          continue;
        }
        // Fetched while the next clips are looked up; the batches read them all.
        for (std::size_t byte = 0; byte < points.size_bytes(); byte += 64) {
          __builtin_prefetch(reinterpret_cast<const char*>(points.data()) + byte);
        }
        worker.screened.push_back(
            {clip.id, points, &worker.bands.For(static_cast<int>(points.size()))});
      }
      // Similar lengths share most columns of a batch.
      std::sort(
          worker.screened.begin(), worker.screened.end(),
          [](const Candidate& a, const Candidate& b) { return a.points.size() < b.points.size(); });
      // The screen drops most of them; the exact pass ranks the rest as soon as they fill a
      // batch, so that the k-th distance tightens early.
      worker.kept.clear();
      InBatches(worker.screened, [&](std::size_t first, std::size_t count) {
        BatchCandidate<Point> batch[kBatchLanes];
        FillBatch(worker.screened, first, count, batch);
        bool kept[kBatchLanes];
        ScreenBatch(query_, std::span<const BatchCandidate<Point>>(batch, count), kept);
        for (std::size_t c = 0; c < count; ++c) {
          if (kept[c]) {
            worker.kept.push_back(worker.screened[first + c]);
          } else {
            ++dropped_by_screen_;
          }
        }
        if (worker.kept.size() >= kBatchLanes) RankKept(worker, kBatchLanes);
      });
      while (!worker.kept.empty()) RankKept(worker, worker.kept.size());
    }
  }

  // Exact DTW of the first `count` (at most kBatchLanes) clips the screen kept.
  void RankKept(Worker& worker, std::size_t count) {
    count = std::min<std::size_t>(count, kBatchLanes);
    BatchCandidate<Point> batch[kBatchLanes];
    FillBatch(worker.kept, 0, count, batch);
    double distance[kBatchLanes];
    BatchDtw(query_, std::span<const BatchCandidate<Point>>(batch, count), distance);
    for (std::size_t c = 0; c < count; ++c) {
      if (std::isinf(distance[c])) {
        ++abandoned_;
      } else {
        ++computed_;
        top_.Offer(worker.kept[c].id, distance[c]);
      }
    }
    worker.kept.erase(worker.kept.begin(), worker.kept.begin() + count);
  }

  void StopAt(std::size_t at) {
    std::size_t current = stop_.load();
    while (at < current && !stop_.compare_exchange_weak(current, at)) {
    }
  }

  const std::span<const Point> query_;
  const bool prune_;
  const std::function<std::span<const Point>(const ScreenedClip&)>& sequence_of_;
  WorkerPool& pool_;
  TopK top_;
  BandCache bands_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::atomic<std::size_t> next_{0}, stop_{0};
  std::atomic<std::int64_t> skipped_{0}, dropped_by_screen_{0}, abandoned_{0}, computed_{0};
};

}  // namespace

template <typename Point>
std::vector<Neighbor> ExactDtwSearch(
    std::span<const Point> query, std::vector<ScreenedClip>& screened, ScreenedBounds bounds, int k,
    double band_fraction,
    const std::function<std::span<const Point>(const ScreenedClip&)>& sequence_of, WorkerPool& pool,
    int threads, SearchStats* stats) {
  if (k <= 0 || query.empty()) return {};
  Cascade<Point> cascade(query, bounds, k, band_fraction, sequence_of, pool, threads);
  std::size_t begin = 0, end = screened.size();
  // Rounds: the next batch of smallest bounds, sorted and visited; what the k-th distance then
  // prunes is dropped before the next round. Rounds grow so that a poor first threshold costs
  // few of them.
  std::size_t round = std::max<std::size_t>(4 * static_cast<std::size_t>(k), 4 * kChunk);
  while (begin < end) {
    const std::size_t stop = std::min(end, begin + round);
    std::nth_element(screened.begin() + begin, screened.begin() + (stop - 1),
                     screened.begin() + end, ScreenedBefore);
    std::sort(screened.begin() + begin, screened.begin() + stop, ScreenedBefore);
    if (cascade.Visit(screened, begin, stop) < stop) break;
    begin = stop;
    round *= 4;
    if (bounds == ScreenedBounds::kVisitOrder) continue;
    const double threshold = cascade.threshold();
    end = std::partition(screened.begin() + begin, screened.begin() + end,
                         [threshold](const ScreenedClip& clip) {
                           return !SummaryPrunes(clip.bound, threshold);
                         }) -
          screened.begin();
  }
  if (stats != nullptr) {
    stats->screened += static_cast<std::int64_t>(screened.size());
    stats->pruned_by_summary += static_cast<std::int64_t>(screened.size()) - cascade.visited();
    cascade.AddStats(*stats);
  }
  return cascade.Take();
}

template std::vector<Neighbor> ExactDtwSearch<FeaturePoint>(
    std::span<const FeaturePoint>, std::vector<ScreenedClip>&, ScreenedBounds, int, double,
    const std::function<std::span<const FeaturePoint>(const ScreenedClip&)>&, WorkerPool&, int,
    SearchStats*);
template std::vector<Neighbor> ExactDtwSearch<Symbol>(
    std::span<const Symbol>, std::vector<ScreenedClip>&, ScreenedBounds, int, double,
    const std::function<std::span<const Symbol>(const ScreenedClip&)>&, WorkerPool&, int,
    SearchStats*);

}  // namespace motionq::search::internal
