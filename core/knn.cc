#include "core/knn.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>

#include "absl/strings/str_cat.h"

namespace motionq {
namespace {

constexpr int kBins = kSymbolCount;
constexpr int kLanes = HistogramIndex::kBlockRows;

// Distances are computed in single precision over the float store. L2 is kept squared during
// the scan (same order) and rooted for the results.
//
// Lanes holds one bin of kLanes clips (GCC vector extension: whole-register arithmetic on any
// x86-64, AVX2 where available through the target clones below).
// The helpers below pass vectors by value but are always inlined, so GCC's note that AVX changes
// the calling convention of such functions never applies.
#pragma GCC diagnostic ignored "-Wpsabi"
using Lanes = float __attribute__((vector_size(kLanes * sizeof(float))));
using LaneBits = std::int32_t __attribute__((vector_size(kLanes * sizeof(float))));

// Branch-free lane-wise helpers: bit operations, which every vector unit has.
[[gnu::always_inline]] inline Lanes Select(LaneBits mask, Lanes a, Lanes b) {
  return __builtin_bit_cast(
      Lanes, (__builtin_bit_cast(LaneBits, a) & mask) | (__builtin_bit_cast(LaneBits, b) & ~mask));
}
[[gnu::always_inline]] inline Lanes Abs(Lanes a) {
  return __builtin_bit_cast(Lanes, __builtin_bit_cast(LaneBits, a) & 0x7fffffff);
}

// Distances of the kLanes clips of a bin-major block (bin b of lane l at block[b * kLanes + l]).
template <HistogramMetric kMetric>
[[gnu::always_inline]] inline Lanes BlockDistances(const float* block, const float* query) {
  Lanes total = {};
  if constexpr (kMetric == HistogramMetric::kChiSquare) {
    // Two bins per division, a/b + c/d = (ad + cb) / bd: the divisions bound the scan. Sums are
    // floored at 1e-18 (a bin is 0 or at least 1/windows), so that a + b == 0 (then the
    // difference is 0 too) divides nothing by zero and products of two sums stay normal.
    const Lanes floor = Lanes{} + 1e-18f;
    for (int b = 0; b < kBins; b += 2) {
      Lanes x0, x1;
      std::memcpy(&x0, block + b * kLanes, sizeof x0);
      std::memcpy(&x1, block + (b + 1) * kLanes, sizeof x1);
      const Lanes q0 = Lanes{} + query[b], q1 = Lanes{} + query[b + 1];
      const Lanes d0 = x0 - q0, d1 = x1 - q1;
      Lanes s0 = x0 + q0, s1 = x1 + q1;
      s0 = Select(s0 > floor, s0, floor);
      s1 = Select(s1 > floor, s1, floor);
      total += (d0 * d0 * s1 + d1 * d1 * s0) / (s0 * s1);
    }
    return total;
  }
  for (int b = 0; b < kBins; ++b) {
    Lanes x;
    std::memcpy(&x, block + b * kLanes, sizeof x);
    const Lanes q = Lanes{} + query[b];
    const Lanes diff = x - q;
    if constexpr (kMetric == HistogramMetric::kL1) {
      total += Abs(diff);
    } else if constexpr (kMetric == HistogramMetric::kL2) {
      total += diff * diff;
    } else {
      total += Select(x < q, x, q);
    }
  }
  if constexpr (kMetric == HistogramMetric::kIntersection) total = 1.0f - total;
  return total;
}

template <HistogramMetric kMetric>
[[gnu::always_inline]] inline void ScanBlocks(const float* blocks, std::size_t count,
                                              const float* query, float* out) {
  for (std::size_t i = 0; i < count; ++i) {
    const Lanes d = BlockDistances<kMetric>(blocks + i * kLanes * kBins, query);
    std::memcpy(out + i * kLanes, &d, sizeof d);
  }
}

// Distances of `count` bin-major blocks; compiled for AVX2 as well, chosen at run time.
__attribute__((target_clones("avx2", "default"))) void Scan(HistogramMetric metric,
                                                            const float* blocks, std::size_t count,
                                                            const float* query, float* out) {
  switch (metric) {
    case HistogramMetric::kL1:
      return ScanBlocks<HistogramMetric::kL1>(blocks, count, query, out);
    case HistogramMetric::kL2:
      return ScanBlocks<HistogramMetric::kL2>(blocks, count, query, out);
    case HistogramMetric::kChiSquare:
      return ScanBlocks<HistogramMetric::kChiSquare>(blocks, count, query, out);
    case HistogramMetric::kIntersection:
      return ScanBlocks<HistogramMetric::kIntersection>(blocks, count, query, out);
  }
}

// The k best (distance, id) pairs of everything offered, by (distance, id).
class NearestSelector {
 public:
  NearestSelector(int k, std::optional<std::int64_t> exclude)
      : k_(static_cast<std::size_t>(k)), exclude_(exclude) {
    best_.reserve(k_ + 1);
  }

  // `count` distances with their ids.
  void Offer(const float* distances, const std::int64_t* ids, std::size_t count) {
    // Whole blocks are skipped on one minimum: once the buffer is full, nearly every block lies
    // entirely above the current k-th distance. Within a block, a lane tied with the k-th
    // distance enters only by a smaller id; coarse histograms tie often, so that test is inline.
    std::size_t i = 0;
    for (; i + kLanes <= count; i += kLanes) {
      float block_min = distances[i];
      for (int l = 1; l < kLanes; ++l) block_min = std::min(block_min, distances[i + l]);
      if (block_min > worst_) continue;
      for (int l = 0; l < kLanes; ++l) Consider(distances[i + l], ids[i + l]);
    }
    for (; i < count; ++i) Consider(distances[i], ids[i]);
  }

  std::vector<Neighbor> Take(HistogramMetric metric) {
    std::vector<Neighbor> result;
    result.reserve(best_.size());
    for (const Entry& e : best_) {
      const double d = metric == HistogramMetric::kL2 ? std::sqrt(static_cast<double>(e.distance))
                                                      : static_cast<double>(e.distance);
      result.push_back({e.id, d});
    }
    return result;
  }

 private:
  struct Entry {
    float distance;
    std::int64_t id;
  };
  static bool Before(const Entry& a, const Entry& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
  }

  [[gnu::always_inline]] void Consider(float distance, std::int64_t id) {
    if (distance > worst_ || (distance == worst_ && id > worst_id_)) return;
    Insert(distance, id);
  }

  void Insert(float distance, std::int64_t id) {
    if (exclude_.has_value() && id == *exclude_) return;
    const Entry entry{distance, id};
    best_.insert(std::upper_bound(best_.begin(), best_.end(), entry, Before), entry);
    if (best_.size() > k_) best_.pop_back();
    if (best_.size() == k_) {
      worst_ = best_.back().distance;
      worst_id_ = best_.back().id;
    }
  }

  const std::size_t k_;
  const std::optional<std::int64_t> exclude_;
  std::vector<Entry> best_;
  // The k-th best once full; until then everything enters.
  float worst_ = std::numeric_limits<float>::infinity();
  std::int64_t worst_id_ = std::numeric_limits<std::int64_t>::max();
};

void ToFloat(const Histogram& histogram, float* out) {
  for (int b = 0; b < kBins; ++b) out[b] = static_cast<float>(histogram[b]);
}

}  // namespace

std::vector<Neighbor> NearestHistograms(std::span<const float> histograms,
                                        std::span<const std::int64_t> ids, const Histogram& query,
                                        int k, HistogramMetric metric,
                                        std::optional<std::int64_t> exclude) {
  const std::size_t count = ids.size();
  if (k <= 0 || count == 0) return {};
  float q[kBins];
  ToFloat(query, q);
  // Row-major input is transposed block by block into the bin-major layout the kernel reads.
  NearestSelector selector(k, exclude);
  float block[kLanes * kBins];
  float distances[kLanes];
  for (std::size_t first = 0; first < count; first += kLanes) {
    std::fill(std::begin(block), std::end(block), 0.0f);
    const std::size_t rows = std::min<std::size_t>(kLanes, count - first);
    for (std::size_t r = 0; r < rows; ++r) {
      for (int b = 0; b < kBins; ++b) block[b * kLanes + r] = histograms[(first + r) * kBins + b];
    }
    Scan(metric, block, 1, q, distances);
    selector.Offer(distances, ids.data() + first, rows);
  }
  return selector.Take(metric);
}

float* HistogramIndex::Slot(std::size_t row) {
  return blocks_.data() + (row / kBlockRows) * kBlockRows * kBins + row % kBlockRows;
}

absl::Status HistogramIndex::Add(std::int64_t id, const Histogram& histogram) {
  if (Contains(id)) return absl::AlreadyExistsError(absl::StrCat("histogram ", id, " exists"));
  const std::size_t row = ids_.size();
  if (row % kBlockRows == 0) blocks_.resize(blocks_.size() + kBlockRows * kBins, 0.0f);
  float* slot = Slot(row);
  for (int b = 0; b < kBins; ++b) slot[b * kBlockRows] = static_cast<float>(histogram[b]);
  rows_.emplace(id, row);
  ids_.push_back(id);
  return absl::OkStatus();
}

absl::Status HistogramIndex::Remove(std::int64_t id) {
  auto it = rows_.find(id);
  if (it == rows_.end()) return absl::NotFoundError(absl::StrCat("histogram ", id, " not found"));
  const std::size_t row = it->second;
  const std::size_t last = ids_.size() - 1;
  rows_.erase(it);
  if (row != last) {
    rows_[ids_[last]] = row;
    ids_[row] = ids_[last];
    const float* from = Slot(last);
    float* to = Slot(row);
    for (int b = 0; b < kBins; ++b) to[b * kBlockRows] = from[b * kBlockRows];
  }
  ids_.pop_back();
  blocks_.resize((ids_.size() + kBlockRows - 1) / kBlockRows * kBlockRows * kBins);
  return absl::OkStatus();
}

bool HistogramIndex::Contains(std::int64_t id) const { return rows_.contains(id); }

std::vector<Neighbor> HistogramIndex::Search(const Histogram& query, int k, HistogramMetric metric,
                                             std::optional<std::int64_t> exclude) const {
  if (k <= 0 || ids_.empty()) return {};
  float q[kBins];
  ToFloat(query, q);
  // A stretch of blocks at a time, so that its distances stay in the L1 cache between the scan
  // and the selection.
  constexpr std::size_t kStretchBlocks = 64;
  NearestSelector selector(k, exclude);
  float distances[kStretchBlocks * kBlockRows];
  const std::size_t blocks = blocks_.size() / (kBlockRows * kBins);
  for (std::size_t first = 0; first < blocks; first += kStretchBlocks) {
    const std::size_t stretch = std::min(kStretchBlocks, blocks - first);
    Scan(metric, blocks_.data() + first * kBlockRows * kBins, stretch, q, distances);
    // Padding lanes of the last block are scanned but never offered.
    const std::size_t first_row = first * kBlockRows;
    selector.Offer(distances, ids_.data() + first_row,
                   std::min(stretch * kBlockRows, ids_.size() - first_row));
  }
  return selector.Take(metric);
}

}  // namespace motionq
