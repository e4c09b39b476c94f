#include "core/knn.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace motionq {
namespace {

constexpr int kBins = kSymbolCount;
constexpr int kLanes = HistogramIndex::kBlockRows;

// Distances are computed in single precision over the float store. L2 is kept squared during
// the scan (same order) and rooted for the results.
template <HistogramMetric kMetric>
float Term(float stored, float query) {
  const float diff = stored - query;
  if constexpr (kMetric == HistogramMetric::kL1) {
    return std::abs(diff);
  } else if constexpr (kMetric == HistogramMetric::kL2) {
    return diff * diff;
  } else if constexpr (kMetric == HistogramMetric::kChiSquare) {
    // a + b == 0 implies diff == 0, so the floor only avoids 0 / 0.
    return diff * diff / std::max(stored + query, std::numeric_limits<float>::min());
  } else {
    return std::min(stored, query);
  }
}

// Distances of kLanes consecutive histograms. Bin b of lane l is at base[b * kBinStride +
// l * kLaneStride]: (1, 8) for a row-major array, (kLanes, 1) for HistogramIndex's blocks, where
// the lane loop is the vectorised one.
template <HistogramMetric kMetric, int kBinStride, int kLaneStride>
void BlockDistances(const float* __restrict base, const float* __restrict query,
                    float* __restrict out) {
  float total[kLanes] = {};
  for (int b = 0; b < kBins; ++b) {
    for (int l = 0; l < kLanes; ++l)
      total[l] += Term<kMetric>(base[b * kBinStride + l * kLaneStride], query[b]);
  }
  for (int l = 0; l < kLanes; ++l) {
    out[l] = kMetric == HistogramMetric::kIntersection ? 1.0f - total[l] : total[l];
  }
}

template <HistogramMetric kMetric, int kBinStride, int kLaneStride>
void ScanBlocks(const float* data, std::size_t blocks, std::size_t block_floats, const float* query,
                float* out) {
  for (std::size_t i = 0; i < blocks; ++i) {
    BlockDistances<kMetric, kBinStride, kLaneStride>(data + i * block_floats, query,
                                                     out + i * kLanes);
  }
}

// Distances of `blocks` blocks; compiled for AVX2 as well, chosen at run time.
template <int kBinStride, int kLaneStride>
__attribute__((target_clones("avx2", "default"))) void Scan(HistogramMetric metric,
                                                            const float* data, std::size_t blocks,
                                                            const float* query, float* out) {
  constexpr std::size_t kBlockFloats = kLanes * kBins;
  switch (metric) {
    case HistogramMetric::kL1:
      return ScanBlocks<HistogramMetric::kL1, kBinStride, kLaneStride>(data, blocks, kBlockFloats,
                                                                       query, out);
    case HistogramMetric::kL2:
      return ScanBlocks<HistogramMetric::kL2, kBinStride, kLaneStride>(data, blocks, kBlockFloats,
                                                                       query, out);
    case HistogramMetric::kChiSquare:
      return ScanBlocks<HistogramMetric::kChiSquare, kBinStride, kLaneStride>(
          data, blocks, kBlockFloats, query, out);
    case HistogramMetric::kIntersection:
      return ScanBlocks<HistogramMetric::kIntersection, kBinStride, kLaneStride>(
          data, blocks, kBlockFloats, query, out);
  }
}

bool Before(float da, std::int64_t ia, float db, std::int64_t ib) {
  return da < db || (da == db && ia < ib);
}

// The k best of `distances` (one per id) by (distance, id).
std::vector<Neighbor> SelectNearest(const float* distances, std::span<const std::int64_t> ids,
                                    int k, HistogramMetric metric,
                                    std::optional<std::int64_t> exclude) {
  struct Entry {
    float distance;
    std::int64_t id;
  };
  std::vector<Entry> best;
  best.reserve(std::min<std::size_t>(ids.size(), static_cast<std::size_t>(k)) + 1);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const float d = distances[i];
    const std::int64_t id = ids[i];
    // Most rows fail this test once the buffer is full.
    if (best.size() == static_cast<std::size_t>(k) &&
        !Before(d, id, best.back().distance, best.back().id)) {
      continue;
    }
    if (exclude.has_value() && id == *exclude) continue;
    auto at = std::upper_bound(
        best.begin(), best.end(), Entry{d, id},
        [](const Entry& a, const Entry& b) { return Before(a.distance, a.id, b.distance, b.id); });
    best.insert(at, Entry{d, id});
    if (best.size() > static_cast<std::size_t>(k)) best.pop_back();
  }
  std::vector<Neighbor> result;
  result.reserve(best.size());
  for (const Entry& e : best) {
    const double d = metric == HistogramMetric::kL2 ? std::sqrt(static_cast<double>(e.distance))
                                                    : static_cast<double>(e.distance);
    result.push_back({e.id, d});
  }
  return result;
}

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
  const std::size_t full_blocks = count / kLanes;
  thread_local std::vector<float> distances;
  distances.resize(full_blocks * kLanes + kLanes);
  Scan<1, kBins>(metric, histograms.data(), full_blocks, q, distances.data());
  if (count > full_blocks * kLanes) {
    // The tail, padded to a whole block.
    float tail[kLanes * kBins] = {};
    std::copy(histograms.begin() + full_blocks * kLanes * kBins, histograms.end(), tail);
    Scan<1, kBins>(metric, tail, 1, q, distances.data() + full_blocks * kLanes);
  }
  return SelectNearest(distances.data(), ids, k, metric, exclude);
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
  const std::size_t blocks = blocks_.size() / (kBlockRows * kBins);
  thread_local std::vector<float> distances;
  distances.resize(blocks * kBlockRows);
  // Padding lanes of the last block are scanned but never selected: SelectNearest reads only
  // the first ids_.size() distances.
  Scan<kBlockRows, 1>(metric, blocks_.data(), blocks, q, distances.data());
  return SelectNearest(distances.data(), ids_, k, metric, exclude);
}

}  // namespace motionq
