// Exact k-nearest-neighbour search over 8-bin histograms.
//
// Histograms are held in contiguous float arrays and scanned linearly; the distance loop has no
// branches and is compiled for AVX2 too (chosen at run time), so it vectorises. Results are sorted
// by (distance, id): equal distances are broken by the smaller id, so results are deterministic.
//
// HistogramIndex is not synchronised: concurrent Search calls are safe, Add/Remove need
// external exclusion against everything else.
#ifndef MOTIONQ_CORE_KNN_H_
#define MOTIONQ_CORE_KNN_H_

#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "absl/status/status.h"
#include "core/histogram_distance.h"
#include "core/symbol.h"

namespace motionq {

struct Neighbor {
  std::int64_t id = 0;
  double distance = 0;
  friend bool operator==(const Neighbor&, const Neighbor&) = default;
};

// The k nearest of `ids.size()` histograms stored in `histograms` (ids.size() * 8 floats, row i
// belongs to ids[i]), skipping `exclude` if given. Fewer than k results when there are fewer
// candidates; k <= 0 gives none. Precondition: histograms.size() == ids.size() * 8.
std::vector<Neighbor> NearestHistograms(std::span<const float> histograms,
                                        std::span<const std::int64_t> ids, const Histogram& query,
                                        int k, HistogramMetric metric,
                                        std::optional<std::int64_t> exclude = std::nullopt);

class HistogramIndex {
 public:
  // Histograms are stored in blocks of kBlockRows: bin-major within a block, so the distance
  // loop runs across kBlockRows clips at once.
  static constexpr int kBlockRows = 8;

  // AlreadyExists if `id` is present.
  absl::Status Add(std::int64_t id, const Histogram& histogram);
  // NotFound if `id` is absent. Moves the last entry into the hole (O(1) after the lookup).
  absl::Status Remove(std::int64_t id);

  std::vector<Neighbor> Search(const Histogram& query, int k, HistogramMetric metric,
                               std::optional<std::int64_t> exclude = std::nullopt) const;

  std::size_t size() const { return ids_.size(); }
  bool Contains(std::int64_t id) const;

 private:
  float* Slot(std::size_t row);  // bin 0 of `row`; bin b is at Slot(row)[b * kBlockRows]

  std::vector<float> blocks_;  // ceil(size() / kBlockRows) blocks of kBlockRows * 8 floats
  std::vector<std::int64_t> ids_;
  std::unordered_map<std::int64_t, std::size_t> rows_;  // id -> row
};

}  // namespace motionq

#endif  // MOTIONQ_CORE_KNN_H_
