#include "core/knn.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/internal/knn_bound.h"

namespace motionq {
namespace {

constexpr int kBins = kSymbolCount;
constexpr int kBlockRows = HistogramIndex::kBlockRows;
constexpr int kGroupRows = HistogramIndex::kGroupRows;

// Distances are computed in single precision over the float store. L2 is kept squared during
// the scan (same order) and rooted for the results.
//
// Lanes<kWidth> holds one bin of kWidth clips (GCC vector extension), one register of the
// instruction set a kernel is compiled for; a block of kBlockRows clips is read kWidth at a time.
// Codes<kWidth>, of the same width, holds one bin's codes of 4 * kWidth clips.
// Each clip's distance is the same float operations in the same order whatever the width, and
// knn.cc is compiled without FMA contraction, so every kernel returns the same bits.
// The helpers below pass vectors by value but are always inlined, so GCC's -Wpsabi notes on
// the calling convention of such functions never apply (switched off in CMakeLists.txt).
template <int kWidth>
struct VectorTypes {  // (an alias template would drop the vector attribute)
  typedef float Lanes __attribute__((vector_size(kWidth * sizeof(float))));
  typedef std::int32_t Bits __attribute__((vector_size(kWidth * sizeof(float))));
  typedef std::uint8_t Codes __attribute__((vector_size(kWidth * sizeof(float))));
};
template <int kWidth>
using Lanes = typename VectorTypes<kWidth>::Lanes;
template <int kWidth>
using LaneBits = typename VectorTypes<kWidth>::Bits;
template <int kWidth>
using Codes = typename VectorTypes<kWidth>::Codes;
static_assert(sizeof(Lanes<16>) == 64 && sizeof(LaneBits<4>) == 16 && sizeof(Codes<16>) == 64);
static_assert(kGroupRows % (4 * 16) == 0 && kGroupRows % kBlockRows == 0);

// Branch-free lane-wise helpers: bit operations, which every vector unit has.
template <int kWidth>
[[gnu::always_inline]] inline Lanes<kWidth> Select(LaneBits<kWidth> mask, Lanes<kWidth> a,
                                                   Lanes<kWidth> b) {
  using Bits = LaneBits<kWidth>;
  return __builtin_bit_cast(
      Lanes<kWidth>, (__builtin_bit_cast(Bits, a) & mask) | (__builtin_bit_cast(Bits, b) & ~mask));
}
template <int kWidth>
[[gnu::always_inline]] inline Lanes<kWidth> Abs(Lanes<kWidth> a) {
  return __builtin_bit_cast(Lanes<kWidth>, __builtin_bit_cast(LaneBits<kWidth>, a) & 0x7fffffff);
}

// The query as the kernels read it. Chi-square visits the bins where the query is non-zero first
// (`active` of them): only those need a division.
struct QueryBins {
  float value[kBins];
  int bin[kBins];
  int active = kBins;
  float natural[kBins];  // value in bin order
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
      prepared.natural[b] = value;
      prepared.bin[next++] = b;
    }
    if (reorder && pass == 0) prepared.active = next;
  }
  return prepared;
}

template <int kWidth>
[[gnu::always_inline]] inline Lanes<kWidth> Load(const float* at) {
  Lanes<kWidth> x;
  std::memcpy(&x, at, sizeof x);
  return x;
}

// Distances of kWidth clips of a bin-major block (bin b of clip l at lanes[b * kBlockRows + l]);
// query value i (broadcast) belongs to the bin at offset[i] = bin * kBlockRows. Loops are
// unrolled, so that `total` stays in a register.
template <HistogramMetric kMetric, int kActive, int kWidth>
[[gnu::always_inline]] inline Lanes<kWidth> BlockDistances(const float* lanes,
                                                           const Lanes<kWidth>* query,
                                                           const int* offset) {
  using V = Lanes<kWidth>;
  V total = {};
  if constexpr (kMetric == HistogramMetric::kChiSquare) {
    // Where the query is q > 0 the sum x + q is positive (bins are non-negative); two such bins
    // share a division, a/b + c/d = (ad + cb) / bd, as the divisions bound the scan.
#pragma GCC unroll 4
    for (int i = 0; i + 1 < kActive; i += 2) {
      const V x0 = Load<kWidth>(lanes + offset[i]), x1 = Load<kWidth>(lanes + offset[i + 1]);
      const V d0 = x0 - query[i], d1 = x1 - query[i + 1];
      const V s0 = x0 + query[i], s1 = x1 + query[i + 1];
      total += (d0 * d0 * s1 + d1 * d1 * s0) / (s0 * s1);
    }
    if constexpr (kActive % 2 == 1) {
      const V x = Load<kWidth>(lanes + offset[kActive - 1]);
      const V d = x - query[kActive - 1];
      total += d * d / (x + query[kActive - 1]);
    }
    // Where the query is 0, (x - 0)^2 / (x + 0) is x (and 0 for x = 0).
#pragma GCC unroll 8
    for (int i = kActive; i < kBins; ++i) total += Load<kWidth>(lanes + offset[i]);
    return total;
  }
#pragma GCC unroll 8
  for (int i = 0; i < kBins; ++i) {
    const V x = Load<kWidth>(lanes + offset[i]);
    const V diff = x - query[i];
    if constexpr (kMetric == HistogramMetric::kL1) {
      total += Abs<kWidth>(diff);
    } else if constexpr (kMetric == HistogramMetric::kL2) {
      total += diff * diff;
    } else {
      total += Select<kWidth>(query[i] < x, query[i], x);  // min(x, q), and NaN for a NaN x
    }
  }
  if constexpr (kMetric == HistogramMetric::kIntersection) total = 1.0f - total;
  return total;
}

// For 4 * kWidth clips of a group (bin b of clip l at codes[b * kGroupRows + l]), the mask of
// those whose bounds of core/internal/knn_bound.h are below the limits, whose distances may beat
// the threshold. Query code i (broadcast) belongs to the bin at offset[i] = bin * kGroupRows;
// codes from kActive on are of bins where the query is 0 (chi-square's Z).
template <int kWidth, int kActive>
[[gnu::always_inline]] inline auto GroupLeft(const std::uint8_t* codes, const Codes<kWidth>* query,
                                             const int* offset,
                                             const internal::PruneLimit::Limits& limits) {
  using C = Codes<kWidth>;
  const C one = C{} + 1, cap = C{} + internal::PruneLimit::kBinCap;
  C total = {}, zero_bins = {};
#pragma GCC unroll 8
  for (int i = 0; i < kBins; ++i) {
    C x;
    std::memcpy(&x, codes + offset[i], sizeof x);
    const C distance = (x > query[i] ? x : query[i]) - (x < query[i] ? x : query[i]);
    const C term = distance > one ? distance : one;
    (i < kActive ? total : zero_bins) += term < cap ? term : cap;
  }
  const C all_limit = C{} + limits.all;
  if constexpr (kActive == kBins) return total < all_limit;
  // Where Z rules a clip out, B is taken as 255, which no limit exceeds (one compare, not two
  // and-ed: GCC 12 scalarises the latter on AVX-512).
  const C ruled_out = C{} + internal::PruneLimit::kNoLimit;
  return (zero_bins < C{} + limits.zero_bins ? total + zero_bins : ruled_out) < all_limit;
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

// Whether any of the kBytes bytes at `mask` is non-zero, read a word at a time.
template <std::size_t kBytes>
[[gnu::always_inline]] inline bool AnySet(const void* mask) {
  using Word =
      std::conditional_t<kBytes % sizeof(std::uint64_t) == 0, std::uint64_t, std::uint32_t>;
  static_assert(kBytes % sizeof(Word) == 0);
  Word words[kBytes / sizeof(Word)];
  std::memcpy(words, mask, sizeof words);
  Word any = 0;
  for (Word word : words) any |= word;
  return any != 0;
}

template <typename Mask>
[[gnu::always_inline]] inline bool AnyLane(Mask mask) {
  return AnySet<sizeof mask>(&mask);
}

// The rows of the index as a kernel reads them.
struct Store {
  const float* blocks;
  const std::uint8_t* codes;
  const std::int64_t* ids;
  std::size_t rows;
};

// Offers `selector` the distances of the rows whose bound does not rule them out: 4 * kWidth
// rows are screened at once, and the distances of the kWidth-row quarters with a row left
// computed together.
template <HistogramMetric kMetric, int kWidth, int kActive = kBins>
[[gnu::always_inline]] inline void ScanBlocks(const Store& store, const QueryBins& prepared,
                                              const internal::PruneLimit& prune,
                                              NearestSelector& selector) {
  static_assert(kBlockRows % kWidth == 0);
  Lanes<kWidth> query[kBins];
  Codes<kWidth> query_codes[kBins];
  int offset[kBins], code_offset[kBins];
  for (int i = 0; i < kBins; ++i) {
    query[i] = Lanes<kWidth>{} + prepared.value[i];
    query_codes[i] = Codes<kWidth>{} + prune.query_codes()[prepared.bin[i]];
    offset[i] = prepared.bin[i] * kBlockRows;
    code_offset[i] = prepared.bin[i] * kGroupRows;
  }
  internal::PruneLimit::Limits limits = prune.For(selector.threshold());
  for (std::size_t group = 0; group < store.rows; group += 4 * kWidth) {
    const std::uint8_t* codes =
        store.codes + group / kGroupRows * (kGroupRows * kBins) + group % kGroupRows;
    const auto left = GroupLeft<kWidth, kActive>(codes, query_codes, code_offset, limits);
    if (!AnyLane(left)) continue;
    std::int8_t quarters[4][kWidth];
    std::memcpy(quarters, &left, sizeof quarters);
    const std::size_t end = std::min(store.rows, group + 4 * kWidth);
    for (std::size_t first = group; first < end; first += kWidth) {
      if (!AnySet<kWidth>(quarters[(first - group) / kWidth])) continue;
      const float* lanes =
          store.blocks + first / kBlockRows * (kBlockRows * kBins) + first % kBlockRows;
      const Lanes<kWidth> d = BlockDistances<kMetric, kActive, kWidth>(lanes, query, offset);
      if (!AnyLane(d < selector.threshold())) continue;
      float distances[kWidth];
      std::memcpy(distances, &d, sizeof d);
      selector.OfferBlock(distances, store.ids + first, std::min<std::size_t>(kWidth, end - first));
      limits = prune.For(selector.threshold());
    }
  }
}

// One chi-square kernel per count of non-zero query bins.
template <int kWidth, int... kActive>
[[gnu::always_inline]] inline void ScanChiSquare(const Store& store, const QueryBins& query,
                                                 const internal::PruneLimit& prune,
                                                 NearestSelector& selector,
                                                 std::integer_sequence<int, kActive...>) {
  (void)((query.active == kActive &&
          (ScanBlocks<HistogramMetric::kChiSquare, kWidth, kActive>(store, query, prune, selector),
           true)) ||
         ...);
}

// Scans every row for `selector`, kWidth clips per float vector operation.
template <int kWidth>
[[gnu::always_inline]] inline void ScanAll(HistogramMetric metric, const Store& store,
                                           const QueryBins& query,
                                           const internal::PruneLimit& prune,
                                           NearestSelector& selector) {
  switch (metric) {
    case HistogramMetric::kL1:
      return ScanBlocks<HistogramMetric::kL1, kWidth>(store, query, prune, selector);
    case HistogramMetric::kL2:
      return ScanBlocks<HistogramMetric::kL2, kWidth>(store, query, prune, selector);
    case HistogramMetric::kChiSquare:
      return ScanChiSquare<kWidth>(store, query, prune, selector,
                                   std::make_integer_sequence<int, kBins + 1>());
    case HistogramMetric::kIntersection:
      return ScanBlocks<HistogramMetric::kIntersection, kWidth>(store, query, prune, selector);
  }
}

// The kernels, one per instruction set. GCC's vector extension lowers a vector wider than the
// target's registers poorly (16 lanes on AVX2 ran 4x slower than 8), so each kernel uses its
// own register width rather than target_clones of one width.
[[gnu::target("avx512f,avx512bw")]] void ScanAvx512(HistogramMetric metric, const Store& store,
                                                    const QueryBins& query,
                                                    const internal::PruneLimit& prune,
                                                    NearestSelector& selector) {
  ScanAll<16>(metric, store, query, prune, selector);
}
[[gnu::target("avx2")]] void ScanAvx2(HistogramMetric metric, const Store& store,
                                      const QueryBins& query, const internal::PruneLimit& prune,
                                      NearestSelector& selector) {
  ScanAll<8>(metric, store, query, prune, selector);
}
void ScanBaseline(HistogramMetric metric, const Store& store, const QueryBins& query,
                  const internal::PruneLimit& prune, NearestSelector& selector) {
  ScanAll<4>(metric, store, query, prune, selector);
}

using ScanFunction = void (*)(HistogramMetric, const Store&, const QueryBins&,
                              const internal::PruneLimit&, NearestSelector&);

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

HistogramIndex::HistogramIndex(InstructionSet kernel)
    : kernel_(IsSupported(kernel) ? kernel : InstructionSet::kBaseline) {}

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
  std::uint8_t* code = codes_.data() + (row / kGroupRows) * kGroupRows * kBins + row % kGroupRows;
  double sum = 0;
  for (int b = 0; b < kBins; ++b) {
    slot[b * kBlockRows] = bins ? bins[b] : kNaN;
    code[b * kGroupRows] = internal::BinCode(slot[b * kBlockRows]);
    if (bins) sum += bins[b];
  }
  largest_row_sum_ = std::max(largest_row_sum_, sum);
}

void HistogramIndex::AppendRow(std::int64_t id) {
  if (ids_.size() % kGroupRows == 0) {
    blocks_.resize(blocks_.size() + kGroupRows * kBins, kNaN);
    codes_.resize(codes_.size() + kGroupRows * kBins, internal::BinCode(kNaN));
  }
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
  largest_row_sum_ = 0;  // WriteRow takes it up again from the rows kept
  for (std::size_t row = 0; row < ids_.size(); ++row) {
    if (IsRemoved(row)) continue;
    float bins[kBins];
    for (int b = 0; b < kBins; ++b) bins[b] = Slot(row)[b * kBlockRows];
    ids_[kept] = ids_[row];
    WriteRow(kept++, bins);
  }
  for (std::size_t row = kept; row < ids_.size(); ++row) WriteRow(row, nullptr);  // padding
  ids_.resize(kept);
  const std::size_t groups = (kept + kGroupRows - 1) / kGroupRows;
  blocks_.resize(groups * kGroupRows * kBins);
  codes_.resize(groups * kGroupRows * kBins);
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
  const QueryBins prepared = PrepareQuery(query, metric);
  KernelFor<ScanFunction>(kernel_, ScanBaseline, ScanAvx2, ScanAvx512)(
      metric, {blocks_.data(), codes_.data(), ids_.data(), ids_.size()}, prepared,
      internal::PruneLimit(metric, prepared.natural, largest_row_sum_), selector);
  return selector.Take(metric);
}

}  // namespace motionq
