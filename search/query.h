// What a search over the clip index asks for and what it returns.
//
// Three rankings: by histogram distance alone (the paper's method), or by DTW distance over
// the clips' normalised window features or their symbol sequences. DTW rankings are exact by
// default: the k nearest clips by DTW among every clip that passes the filter, exactly as
// DtwDistance over each of them and a sort by (distance, id) would give them. With
// `candidates` > 0 they are approximate: only a shortlist of the `candidates` clips nearest by
// profile (their mean points over slices of normalised time, internal/segment_summaries.h) is
// ranked by DTW (faster; recall measured in bench/README.md).
#ifndef MOTIONQ_SEARCH_QUERY_H_
#define MOTIONQ_SEARCH_QUERY_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/dtw.h"
#include "core/histogram_distance.h"
#include "core/symbol.h"
#include "search/indexed_clip.h"

namespace motionq::search {

enum class Rerank : std::uint8_t { kNone, kDtwFeatures, kDtwSymbols };

// "none", "dtw-features", "dtw-symbols".
std::string_view RerankName(Rerank rerank);
absl::StatusOr<Rerank> ParseRerank(std::string_view name);

// The Sakoe-Chiba band of DTW rankings, as a fraction of normalised time (core/dtw.h).
inline constexpr double kDefaultBand = 0.2;
// Candidates of the approximate mode when a caller asks for it without a number.
inline constexpr int kDefaultApproximateCandidates = 16;
inline constexpr int kMaxK = 1000;

// The query: a stored clip's or an example's histogram, normalised features and symbols, under
// the index's codebook. The spans must outlive the search.
struct SearchQuery {
  Histogram histogram{};
  std::span<const FeaturePoint> features = {};  // needed by kDtwFeatures
  std::span<const Symbol> symbols = {};         // needed by kDtwSymbols
};

struct SearchOptions {
  int k = 10;  // 1..kMaxK
  HistogramMetric metric = HistogramMetric::kChiSquare;
  Rerank rerank = Rerank::kDtwFeatures;
  // 0: exact. C > 0: approximate, the C nearest by profile ranked by DTW (at least k).
  int candidates = 0;
  double band_fraction = kDefaultBand;
  IndexFilter filter;
  std::optional<std::int64_t> exclude;  // e.g. the query clip itself
  // Threads one exact search may use (the calling one included; at most one per core), 0 for
  // one per core. They share the summary pass and the DTW; cores busy with other searches
  // leave a search to the threads it has, so concurrent searches do not wait for each other.
  int threads = 0;
};

struct SearchHit {
  std::shared_ptr<const IndexedClipInfo> clip;  // never null; shared with the index
  double distance = 0;                          // the ranking's: histogram distance or DTW distance
  double histogram_distance = 0;                // always the histogram distance
};

// Where an exact DTW search's work went, clip by clip (a clip is counted once, at the stage
// that dropped it).
struct SearchStats {
  std::int64_t screened = 0;           // clips bounded by their segment summaries
  std::int64_t pruned_by_summary = 0;  // dropped on that bound alone
  std::int64_t skipped = 0;            // excluded or filtered out
  std::int64_t dropped_by_screen = 0;  // by the single-precision DTW screen
  std::int64_t abandoned = 0;          // exact DTW started and abandoned
  std::int64_t computed = 0;           // DTW computed in full
};

}  // namespace motionq::search

#endif  // MOTIONQ_SEARCH_QUERY_H_
