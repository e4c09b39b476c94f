#include "core/knn.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace motionq {
namespace {

constexpr int kBins = kSymbolCount;

// Distances are computed in single precision over the float store. L2 is kept squared during
// the scan (same order) and rooted for the results.
template <HistogramMetric kMetric>
void ScanDistances(const float* __restrict histograms, std::size_t count, const float* query,
                   float* __restrict out) {
  for (std::size_t i = 0; i < count; ++i) {
    const float* row = histograms + i * kBins;
    float total = 0;
    for (int b = 0; b < kBins; ++b) {
      const float diff = row[b] - query[b];
      if constexpr (kMetric == HistogramMetric::kL1) {
        total += std::abs(diff);
      } else if constexpr (kMetric == HistogramMetric::kL2) {
        total += diff * diff;
      } else if constexpr (kMetric == HistogramMetric::kChiSquare) {
        // a + b == 0 implies diff == 0, so the floor only avoids 0 / 0.
        total += diff * diff / std::max(row[b] + query[b], std::numeric_limits<float>::min());
      } else {
        total += std::min(row[b], query[b]);
      }
    }
    out[i] = kMetric == HistogramMetric::kIntersection ? 1.0f - total : total;
  }
}

bool Before(float da, std::int64_t ia, float db, std::int64_t ib) {
  return da < db || (da == db && ia < ib);
}

}  // namespace

std::vector<Neighbor> NearestHistograms(std::span<const float> histograms,
                                        std::span<const std::int64_t> ids, const Histogram& query,
                                        int k, HistogramMetric metric,
                                        std::optional<std::int64_t> exclude) {
  const std::size_t count = ids.size();
  if (k <= 0 || count == 0) return {};
  float q[kBins];
  for (int b = 0; b < kBins; ++b) q[b] = static_cast<float>(query[b]);
  thread_local std::vector<float> distances;
  distances.resize(count);
  switch (metric) {
    case HistogramMetric::kL1:
      ScanDistances<HistogramMetric::kL1>(histograms.data(), count, q, distances.data());
      break;
    case HistogramMetric::kL2:
      ScanDistances<HistogramMetric::kL2>(histograms.data(), count, q, distances.data());
      break;
    case HistogramMetric::kChiSquare:
      ScanDistances<HistogramMetric::kChiSquare>(histograms.data(), count, q, distances.data());
      break;
    case HistogramMetric::kIntersection:
      ScanDistances<HistogramMetric::kIntersection>(histograms.data(), count, q, distances.data());
      break;
  }
  // Selection: a small sorted buffer of the best k; most rows fail the threshold test.
  struct Entry {
    float distance;
    std::int64_t id;
  };
  std::vector<Entry> best;
  best.reserve(std::min<std::size_t>(count, static_cast<std::size_t>(k)) + 1);
  for (std::size_t i = 0; i < count; ++i) {
    const float d = distances[i];
    const std::int64_t id = ids[i];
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

absl::Status HistogramIndex::Add(std::int64_t id, const Histogram& histogram) {
  if (Contains(id)) return absl::AlreadyExistsError(absl::StrCat("histogram ", id, " exists"));
  rows_.emplace(id, ids_.size());
  ids_.push_back(id);
  for (double bin : histogram) histograms_.push_back(static_cast<float>(bin));
  return absl::OkStatus();
}

absl::Status HistogramIndex::Remove(std::int64_t id) {
  auto it = rows_.find(id);
  if (it == rows_.end()) return absl::NotFoundError(absl::StrCat("histogram ", id, " not found"));
  const std::size_t row = it->second;
  const std::size_t last = ids_.size() - 1;
  rows_.erase(it);
  if (row != last) rows_[ids_[last]] = row;
  ids_[row] = ids_[last];
  std::copy_n(histograms_.begin() + last * kBins, kBins, histograms_.begin() + row * kBins);
  ids_.pop_back();
  histograms_.resize(last * kBins);
  return absl::OkStatus();
}

bool HistogramIndex::Contains(std::int64_t id) const { return rows_.contains(id); }

std::vector<Neighbor> HistogramIndex::Search(const Histogram& query, int k, HistogramMetric metric,
                                             std::optional<std::int64_t> exclude) const {
  return NearestHistograms(histograms_, ids_, query, k, metric, exclude);
}

}  // namespace motionq
