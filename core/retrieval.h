// Clip retrieval: exact histogram k-NN, optionally re-ranked by dynamic time warping.
//
// With re-ranking, the `candidates` nearest clips by histogram distance are re-scored by DTW
// over their normalised per-window features (kDtwFeatures) or their symbol sequences
// (kDtwSymbols), and the k best by DTW distance are returned (ties by id). The histogram
// prefilter keeps the number of DTW evaluations at `candidates` per query; DTW abandons early
// once it cannot beat the current k-th best.
//
// RetrievalIndex: concurrent Search calls are safe; Add needs external exclusion.
#ifndef MOTIONQ_CORE_RETRIEVAL_H_
#define MOTIONQ_CORE_RETRIEVAL_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/dtw.h"
#include "core/histogram_distance.h"
#include "core/knn.h"
#include "core/symbol.h"

namespace motionq {

enum class Rerank : std::uint8_t { kNone, kDtwFeatures, kDtwSymbols };

// The names of util/option_names.h: "none", "dtw-features", "dtw-symbols".
std::string_view RerankName(Rerank rerank);
absl::StatusOr<Rerank> ParseRerank(std::string_view name);

struct RetrievalOptions {
  HistogramMetric metric = HistogramMetric::kChiSquare;
  Rerank rerank = Rerank::kDtwFeatures;
  int candidates = 16;  // histogram candidates re-ranked by DTW
  DtwOptions dtw = {.band_fraction = 0.2};
};

// What retrieval knows of one clip. `features` are normalised (Codebook::Normalise).
struct RetrievalItem {
  Histogram histogram{};
  FeatureMatrix features;
  std::vector<Symbol> symbols;
};

// Re-scores candidates[i] by dtw_distance(i, options), a DTW distance under `options`: `dtw`
// with abandon_above lowered to the k-th best so far (an abandoned candidate scores +infinity).
// Returns the k best, sorted by (distance, candidate id), each by its index in `candidates`.
using CandidateDtw = std::function<double(std::size_t candidate, const DtwOptions& options)>;
struct RescoredCandidate {
  std::size_t candidate = 0;  // index into the candidates given
  double distance = 0;        // its DTW distance
};
std::vector<RescoredCandidate> RerankByDtw(std::span<const Neighbor> candidates,
                                           const CandidateDtw& dtw_distance, int k,
                                           const DtwOptions& dtw);

class RetrievalIndex {
 public:
  // AlreadyExists if `id` is present.
  absl::Status Add(std::int64_t id, RetrievalItem item);

  std::vector<Neighbor> Search(const RetrievalItem& query, int k, const RetrievalOptions& options,
                               std::optional<std::int64_t> exclude = std::nullopt) const;

  std::size_t size() const { return items_.size(); }

 private:
  HistogramIndex histograms_;
  std::unordered_map<std::int64_t, RetrievalItem> items_;
};

}  // namespace motionq

#endif  // MOTIONQ_CORE_RETRIEVAL_H_
