// Exact k-nearest-neighbour search over 8-bin histograms.
//
// Histograms are held in contiguous float arrays and scanned linearly; the distance loop has no
// branches and is compiled for AVX-512 and AVX2 too (chosen at run time), so it vectorises, and
// a vector of clips is looked at one by one only when one of them would enter the result. Before
// their distances, rows are screened by a lower bound computed from 8-bit codes of their bins
// (core/internal/knn_bound.h), which skips rows that cannot enter without changing any result
// (how many depends on the data: most when many clips share the query's histogram). Results
// are sorted by (distance, id): equal distances are broken by the smaller id, so results are
// deterministic.
//
// HistogramIndex is not synchronised: concurrent Search calls are safe, Add/Remove need
// external exclusion against everything else.
#ifndef MOTIONQ_CORE_KNN_H_
#define MOTIONQ_CORE_KNN_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "core/histogram_distance.h"
#include "core/instruction_set.h"
#include "core/internal/cache_line_allocator.h"
#include "core/symbol.h"

namespace motionq {

struct Neighbor {
  std::int64_t id = 0;
  double distance = 0;
  friend bool operator==(const Neighbor&, const Neighbor&) = default;
};

class HistogramIndex {
 public:
  // Histograms are stored in blocks of kBlockRows: bin-major within a block, so the distance
  // loop runs across the clips of a block, one vector register of them at a time. Their codes
  // are stored alike in groups of kGroupRows (four blocks), read four times as many at a time.
  static constexpr int kBlockRows = 16;
  static constexpr int kGroupRows = 4 * kBlockRows;

  // An unsupported `kernel` falls back to the baseline one.
  explicit HistogramIndex(InstructionSet kernel = FastestInstructionSet());

  // AlreadyExists if `id` is present; InvalidArgument if a bin is negative or not finite.
  // Ids are best added in ascending order (appended in O(1)); a smaller id shifts the rows
  // after it.
  absl::Status Add(std::int64_t id, const Histogram& histogram);
  // NotFound if `id` is absent. Amortised O(1) after the lookup: removed rows are skipped by
  // the scan and compacted once they are a quarter of all rows.
  absl::Status Remove(std::int64_t id);

  // The k nearest histograms to `query`, skipping `exclude` and, when `admit` is given, every id
  // it returns false for. `admit` is called only for ids close enough to enter the result, on
  // the calling thread.
  std::vector<Neighbor> Search(const Histogram& query, int k, HistogramMetric metric,
                               std::optional<std::int64_t> exclude = std::nullopt,
                               const std::function<bool(std::int64_t)>& admit = nullptr) const;

  std::size_t size() const { return ids_.size() - removed_; }
  bool Contains(std::int64_t id) const;

 private:
  // Rows are kept in ascending id order, so of equal distances the first one scanned has the
  // smaller id and the scan needs no tie test. Removed rows and the padding lanes of the last
  // group hold NaN, which compares below no distance (and code 255).
  std::size_t LowerBound(std::int64_t id) const;
  std::optional<std::size_t> LiveRow(std::int64_t id) const;  // the row of a stored id
  bool IsRemoved(std::size_t row) const;
  // bins[b] for b < 8, or NaN when null; also its codes, and largest_row_sum_
  void WriteRow(std::size_t row, const float* bins);
  void AppendRow(std::int64_t id);  // a NaN row
  void Compact();
  float* Slot(std::size_t row);  // bin 0 of `row`; bin b is at Slot(row)[b * kBlockRows]
  const float* Slot(std::size_t row) const;

  // ceil(ids_.size() / kGroupRows) groups, as blocks of kBlockRows * 8 floats and as
  // kGroupRows * 8 codes; each bin of a block, and of a group, on its own cache line
  std::vector<float, internal::CacheLineAllocator<float>> blocks_;
  std::vector<std::uint8_t, internal::CacheLineAllocator<std::uint8_t>> codes_;
  double largest_row_sum_ = 0;     // of the bins of any row added (since the last compaction)
  std::vector<std::int64_t> ids_;  // ascending; removed rows keep their id until compacted
  std::size_t removed_ = 0;
  InstructionSet kernel_;
};

}  // namespace motionq

#endif  // MOTIONQ_CORE_KNN_H_
