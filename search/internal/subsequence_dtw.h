// The subsequence DTW behind FindSegments (search/subsequence_search.h): the band of a match
// followed from its start, and the search with or without its bounds (the exhaustive form is
// the baseline the benchmark and tests compare against).
//
// Thread safety: pure functions.
#ifndef MOTIONQ_SEARCH_INTERNAL_SUBSEQUENCE_DTW_H_
#define MOTIONQ_SEARCH_INTERNAL_SUBSEQUENCE_DTW_H_

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "search/subsequence_search.h"

namespace motionq::search::internal {

// The cells a match may use, as offsets from its first window: row i (query window i) may use
// offsets lo[i]..hi[i]. lo and hi are non-decreasing, lo[0] = 0, hi[i] <= max_length - 1, and
// every allowed cell is reachable from (0, 0).
struct SubsequenceBand {
  int min_length = 1;
  int max_length = 1;
  std::vector<int> lo, hi;
};
// query_length >= 1; ratios and band as validated by ValidateSegmentSearch.
SubsequenceBand MakeSubsequenceBand(int query_length, double min_length_ratio,
                                    double max_length_ratio, double band_fraction);

// kExhaustive follows every start of every clip in full (no bound, no early abandoning).
enum class Pruning : std::uint8_t { kBounds, kExhaustive };

// FindSegments without validation (the options must be valid for the query).
std::vector<SegmentMatch> SearchSegments(
    const SearchQuery& query, std::span<const std::shared_ptr<const IndexedClipInfo>> clips,
    const SegmentSearchOptions& options, Pruning pruning, SegmentSearchStats* stats);

}  // namespace motionq::search::internal

#endif  // MOTIONQ_SEARCH_INTERNAL_SUBSEQUENCE_DTW_H_
