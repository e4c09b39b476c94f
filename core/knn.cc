#include "core/knn.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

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
// The helpers below pass vectors by value but are always inlined, so GCC's -Wpsabi notes on
// the calling convention of such functions never apply (switched off in CMakeLists.txt).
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

// The query as the kernels read it. Chi-square visits the bins where the query is non-zero first
// (`active` of them): only those need a division.
struct QueryBins {
  float value[kBins];
  int bin[kBins];
  int active = kBins;
};

QueryBins PrepareQuery(const Histogram& query, HistogramMetric metric) {
  QueryBins prepared;
  int next = 0;
  const bool reorder = metric == HistogramMetric::kChiSquare;
  for (int pass = 0; pass < (reorder ? 2 : 1); ++pass) {
    for (int b = 0; b < kBins; ++b) {
      const float value = static_cast<float>(query[b]);  // as the kernel divides by it
      if (reorder && (value != 0) != (pass == 0)) continue;
      prepared.value[next] = value;
      prepared.bin[next++] = b;
    }
    if (reorder && pass == 0) prepared.active = next;
  }
  return prepared;
}

[[gnu::always_inline]] inline Lanes Load(const float* at) {
  Lanes x;
  std::memcpy(&x, at, sizeof x);
  return x;
}

// Distances of the kLanes clips of a bin-major block (bin b of lane l at block[b * kLanes + l]);
// query value i (broadcast) belongs to the bin at offset[i] = bin * kLanes. Loops are unrolled,
// so that `total` stays in a register.
template <HistogramMetric kMetric, int kActive>
[[gnu::always_inline]] inline Lanes BlockDistances(const float* block, const Lanes* query,
                                                   const int* offset) {
  Lanes total = {};
  if constexpr (kMetric == HistogramMetric::kChiSquare) {
    // Where the query is q > 0 the sum x + q is positive (bins are non-negative); two such bins
    // share a division, a/b + c/d = (ad + cb) / bd, as the divisions bound the scan.
#pragma GCC unroll 4
    for (int i = 0; i + 1 < kActive; i += 2) {
      const Lanes x0 = Load(block + offset[i]), x1 = Load(block + offset[i + 1]);
      const Lanes d0 = x0 - query[i], d1 = x1 - query[i + 1];
      const Lanes s0 = x0 + query[i], s1 = x1 + query[i + 1];
      total += (d0 * d0 * s1 + d1 * d1 * s0) / (s0 * s1);
    }
    if constexpr (kActive % 2 == 1) {
      const Lanes x = Load(block + offset[kActive - 1]);
      const Lanes d = x - query[kActive - 1];
      total += d * d / (x + query[kActive - 1]);
    }
    // Where the query is 0, (x - 0)^2 / (x + 0) is x (and 0 for x = 0).
#pragma GCC unroll 8
    for (int i = kActive; i < kBins; ++i) total += Load(block + offset[i]);
    return total;
  }
#pragma GCC unroll 8
  for (int i = 0; i < kBins; ++i) {
    const Lanes x = Load(block + offset[i]);
    const Lanes diff = x - query[i];
    if constexpr (kMetric == HistogramMetric::kL1) {
      total += Abs(diff);
    } else if constexpr (kMetric == HistogramMetric::kL2) {
      total += diff * diff;
    } else {
      total += Select(query[i] < x, query[i], x);  // min(x, q), and NaN for a NaN x
    }
  }
  if constexpr (kMetric == HistogramMetric::kIntersection) total = 1.0f - total;
  return total;
}

// The k best (distance, id) pairs of everything offered, by (distance, id). Offers must come in
// ascending id order: a distance equal to the k-th best then never enters.
class NearestSelector {
 public:
  NearestSelector(int k, std::optional<std::int64_t> exclude,
                  const std::function<bool(std::int64_t)>& admit)
      : k_(static_cast<std::size_t>(k)), exclude_(exclude), admit_(admit) {
    best_.reserve(k_ + 1);
  }

  // Only a distance below this can enter.
  float threshold() const { return worst_; }

  // The first `count` lanes of a block whose distances reach below threshold().
  [[gnu::noinline]] void OfferBlock(const float* distances, const std::int64_t* ids,
                                    std::size_t count) {
    for (std::size_t l = 0; l < count; ++l) {
      if (distances[l] < worst_) Insert(distances[l], ids[l]);
    }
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

  void Insert(float distance, std::int64_t id) {
    if (exclude_.has_value() && id == *exclude_) return;
    if (admit_ && !admit_(id)) return;
    // Equal distances already held came earlier, with smaller ids: the new entry goes after.
    const auto at = std::upper_bound(best_.begin(), best_.end(), distance,
                                     [](float d, const Entry& e) { return d < e.distance; });
    best_.insert(at, Entry{distance, id});
    if (best_.size() > k_) best_.pop_back();
    if (best_.size() == k_) worst_ = best_.back().distance;
  }

  const std::size_t k_;
  const std::optional<std::int64_t> exclude_;
  const std::function<bool(std::int64_t)>& admit_;
  std::vector<Entry> best_;
  float worst_ = std::numeric_limits<float>::infinity();  // the k-th best once full
};

[[gnu::always_inline]] inline bool AnyLane(LaneBits mask) {
  std::uint64_t words[sizeof mask / sizeof(std::uint64_t)];
  std::memcpy(words, &mask, sizeof mask);
  std::uint64_t any = 0;
  for (std::uint64_t word : words) any |= word;
  return any != 0;
}

template <HistogramMetric kMetric, int kActive = kBins>
[[gnu::always_inline]] inline void ScanBlocks(const float* blocks, const std::int64_t* ids,
                                              std::size_t rows, const QueryBins& prepared,
                                              NearestSelector& selector) {
  Lanes query[kBins];
  int offset[kBins];
  for (int i = 0; i < kBins; ++i) {
    query[i] = Lanes{} + prepared.value[i];
    offset[i] = prepared.bin[i] * kLanes;
  }
  for (std::size_t first = 0; first < rows; first += kLanes) {
    const Lanes d = BlockDistances<kMetric, kActive>(blocks + first * kBins, query, offset);
    if (!AnyLane(d < selector.threshold())) continue;
    float distances[kLanes];
    std::memcpy(distances, &d, sizeof d);
    selector.OfferBlock(distances, ids + first, std::min<std::size_t>(kLanes, rows - first));
  }
}

// One chi-square kernel per count of non-zero query bins.
template <int... kActive>
[[gnu::always_inline]] inline void ScanChiSquare(const float* blocks, const std::int64_t* ids,
                                                 std::size_t rows, const QueryBins& query,
                                                 NearestSelector& selector,
                                                 std::integer_sequence<int, kActive...>) {
  (void)((query.active == kActive &&
          (ScanBlocks<HistogramMetric::kChiSquare, kActive>(blocks, ids, rows, query, selector),
           true)) ||
         ...);
}

// Offers every row's distance to `selector`; compiled for AVX2 as well, chosen at run time.
__attribute__((target_clones("avx2", "default"))) void Scan(
    HistogramMetric metric, const float* blocks, const std::int64_t* ids, std::size_t rows,
    const QueryBins& query, NearestSelector& selector) {
  switch (metric) {
    case HistogramMetric::kL1:
      return ScanBlocks<HistogramMetric::kL1>(blocks, ids, rows, query, selector);
    case HistogramMetric::kL2:
      return ScanBlocks<HistogramMetric::kL2>(blocks, ids, rows, query, selector);
    case HistogramMetric::kChiSquare:
      return ScanChiSquare(blocks, ids, rows, query, selector,
                           std::make_integer_sequence<int, kBins + 1>());
    case HistogramMetric::kIntersection:
      return ScanBlocks<HistogramMetric::kIntersection>(blocks, ids, rows, query, selector);
  }
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

std::size_t HistogramIndex::LowerBound(std::int64_t id) const {
  return static_cast<std::size_t>(std::lower_bound(ids_.begin(), ids_.end(), id) - ids_.begin());
}

bool HistogramIndex::IsRemoved(std::size_t row) const { return std::isnan(Slot(row)[0]); }

float* HistogramIndex::Slot(std::size_t row) {
  return blocks_.data() + (row / kBlockRows) * kBlockRows * kBins + row % kBlockRows;
}

const float* HistogramIndex::Slot(std::size_t row) const {
  return blocks_.data() + (row / kBlockRows) * kBlockRows * kBins + row % kBlockRows;
}

void HistogramIndex::WriteRow(std::size_t row, const float* bins) {
  float* slot = Slot(row);
  for (int b = 0; b < kBins; ++b) slot[b * kBlockRows] = bins ? bins[b] : kNaN;
}

void HistogramIndex::AppendRow(std::int64_t id) {
  if (ids_.size() % kBlockRows == 0) blocks_.resize(blocks_.size() + kBlockRows * kBins, kNaN);
  ids_.push_back(id);
}

absl::Status HistogramIndex::Add(std::int64_t id, const Histogram& histogram) {
  float bins[kBins];
  for (int b = 0; b < kBins; ++b) {
    if (!(histogram[b] >= 0 && std::isfinite(histogram[b]))) {
      return absl::InvalidArgumentError(absl::StrCat(
          "histogram ", id, ": bin ", b, " is ", histogram[b], ", expected a finite value >= 0"));
    }
    bins[b] = static_cast<float>(histogram[b]);
  }
  const std::size_t row = LowerBound(id);
  if (row < ids_.size() && ids_[row] == id) {
    if (!IsRemoved(row)) return absl::AlreadyExistsError(absl::StrCat("histogram ", id, " exists"));
    --removed_;
  } else {
    AppendRow(id);
    for (std::size_t r = ids_.size() - 1; r > row; --r) {
      ids_[r] = ids_[r - 1];
      float moved[kBins];
      for (int b = 0; b < kBins; ++b) moved[b] = Slot(r - 1)[b * kBlockRows];
      WriteRow(r, moved);
    }
    ids_[row] = id;
  }
  WriteRow(row, bins);
  return absl::OkStatus();
}

absl::Status HistogramIndex::Remove(std::int64_t id) {
  const std::optional<std::size_t> row = LiveRow(id);
  if (!row) return absl::NotFoundError(absl::StrCat("histogram ", id, " not found"));
  WriteRow(*row, nullptr);
  ++removed_;
  if (removed_ * 4 > ids_.size()) Compact();
  return absl::OkStatus();
}

void HistogramIndex::Compact() {
  std::size_t kept = 0;
  for (std::size_t row = 0; row < ids_.size(); ++row) {
    if (IsRemoved(row)) continue;
    float bins[kBins];
    for (int b = 0; b < kBins; ++b) bins[b] = Slot(row)[b * kBlockRows];
    ids_[kept] = ids_[row];
    WriteRow(kept++, bins);
  }
  for (std::size_t row = kept; row < ids_.size(); ++row) WriteRow(row, nullptr);  // padding
  ids_.resize(kept);
  blocks_.resize((kept + kBlockRows - 1) / kBlockRows * kBlockRows * kBins);
  removed_ = 0;
}

std::optional<std::size_t> HistogramIndex::LiveRow(std::int64_t id) const {
  const std::size_t row = LowerBound(id);
  if (row == ids_.size() || ids_[row] != id || IsRemoved(row)) return std::nullopt;
  return row;
}

bool HistogramIndex::Contains(std::int64_t id) const { return LiveRow(id).has_value(); }

std::vector<Neighbor> HistogramIndex::Search(const Histogram& query, int k, HistogramMetric metric,
                                             std::optional<std::int64_t> exclude,
                                             const std::function<bool(std::int64_t)>& admit) const {
  if (k <= 0 || size() == 0) return {};
  NearestSelector selector(k, exclude, admit);
  Scan(metric, blocks_.data(), ids_.data(), ids_.size(), PrepareQuery(query, metric), selector);
  return selector.Take(metric);
}

}  // namespace motionq
