// Exact DTW k-nearest-neighbour search over screened clips: the cascade after the segment
// summaries (segment_summaries.h). Clips are visited in increasing order of their summary
// bound, so the k-th best distance falls early; a clip is dropped as soon as its summary bound
// exceeds the current k-th distance, or else by DTW itself, abandoned once every cell of a row
// exceeds it: first a single-precision screen, then exact DTW for the clips it keeps, both on
// 16 clips of similar lengths at once (batch_dtw.h). What is returned is exactly the first k of
// every clip's DtwDistance sorted by (distance, id). An approximate search passes its shortlist
// in the order to visit it, and gets the exact k nearest of the shortlist.
//
// Floating-point care: summary bounds are floats and prune only when above the k-th distance by
// a relative 1e-4 (their rounding is below 2e-6); DTW abandons above it by a relative 1e-9.
// Neither changes any result, they only prune slightly less.
//
// Thread safety: `sequence_of` is called from up to `threads` threads of `pool` at once (the
// caller's included).
#ifndef MOTIONQ_SEARCH_INTERNAL_EXACT_DTW_SEARCH_H_
#define MOTIONQ_SEARCH_INTERNAL_EXACT_DTW_SEARCH_H_

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/knn.h"
#include "search/internal/segment_summaries.h"
#include "search/query.h"
#include "util/parallel.h"

namespace motionq::search::internal {

// What the screened clips' `bound` holds: lower bounds (clips above the k-th distance are
// dropped unseen), or only the order to visit them in (every clip is ranked: an approximate
// search's shortlist, with the exact k nearest of it returned).
enum class ScreenedBounds : std::uint8_t { kLowerBounds, kVisitOrder };

// `sequence_of(clip)` returns the screened clip's sequence, or an empty span to skip it.
// `screened` is reordered.
template <typename Point>
std::vector<Neighbor> ExactDtwSearch(
    std::span<const Point> query, std::vector<ScreenedClip>& screened, ScreenedBounds bounds, int k,
    double band_fraction,
    const std::function<std::span<const Point>(const ScreenedClip&)>& sequence_of, WorkerPool& pool,
    int threads, SearchStats* stats);

}  // namespace motionq::search::internal

#endif  // MOTIONQ_SEARCH_INTERNAL_EXACT_DTW_SEARCH_H_
